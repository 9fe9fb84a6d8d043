#pragma once
// --view: the live view window, drawn by the separate heed-view program (heed/view/stream.h),
// which is looked for beside the running executable (highgui's libGL must never meet OSMesa in
// one binary, docs/notes.md). Each frame's panel is composed here and sent over the stream.

#include <functional>
#include <memory>
#include <string>

#include "heed/loop/loop.h"

namespace heed::app {

class LiveView {
 public:
  /// `source` names what is shown (window title, panel caption). Throws std::invalid_argument
  /// when there is no display or no heed-view beside this executable.
  explicit LiveView(std::string source);
  ~LiveView();
  /// Sends the frame's panel; a closed window is reported once on stderr and the run goes on.
  void Show(const loop::FrameEvent& event);
  std::function<void(const loop::FrameEvent&)> Callback() {
    return [this](const loop::FrameEvent& e) { Show(e); };
  }

 private:
  struct Process;
  std::string source_;
  std::unique_ptr<Process> process_;
};

/// With `view`, a LiveView wired into *on_frame; else null (and *on_frame untouched).
std::unique_ptr<LiveView> MaybeView(bool view, const std::string& source,
                                    std::function<void(const loop::FrameEvent&)>* on_frame);

}  // namespace heed::app
