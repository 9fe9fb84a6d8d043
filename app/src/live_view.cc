#include "heed/app/live_view.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "heed/view/panel.h"
#include "heed/view/stream.h"

namespace heed::app {

struct LiveView::Process {
  std::unique_ptr<view::ViewerProcess> viewer;
};

LiveView::LiveView(std::string source) : source_(std::move(source)) {
  const std::string no_display = view::NoDisplayReason();
  if (!no_display.empty()) throw std::invalid_argument("--view: " + no_display);
  const auto viewer = std::filesystem::read_symlink("/proc/self/exe").parent_path() / "heed-view";
  if (!std::filesystem::exists(viewer)) {
    throw std::invalid_argument("--view: " + viewer.string() +
                                " not found (it is built when OpenCV's highgui is installed)");
  }
  process_ = std::make_unique<Process>();
  process_->viewer = std::make_unique<view::ViewerProcess>(
      viewer.string(), std::vector<std::string>{"--title", "heed: " + source_});
}

LiveView::~LiveView() {
  process_->viewer->Close();
  std::fprintf(stderr, "heed: view: %lld frames sent, %lld dropped while the viewer lagged\n",
               static_cast<long long>(process_->viewer->sent()),
               static_cast<long long>(process_->viewer->dropped()));
}

void LiveView::Show(const loop::FrameEvent& e) {
  if (!process_->viewer->open()) return;
  const cv::Mat panel =
      view::ComposeViewPanel(e.frame.left_bgr, e.output, e.debug, e.frame.pantilt, source_);
  if (!process_->viewer->Show(panel))
    std::fprintf(stderr, "\nheed: view window closed; going on\n");
}

std::unique_ptr<LiveView> MaybeView(bool view, const std::string& source,
                                    std::function<void(const loop::FrameEvent&)>* on_frame) {
  if (!view) return nullptr;
  auto live_view = std::make_unique<LiveView>(source);
  *on_frame = live_view->Callback();
  return live_view;
}

}  // namespace heed::app
