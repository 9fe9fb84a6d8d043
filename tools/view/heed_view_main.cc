// heed-view: shows the live view that `heed run|live|replay --view` sends on standard input
// (heed/view/stream.h) in a window. It links OpenCV's highgui (and so libGL) and never OSMesa.
// Keys: q or Esc closes the window; heed goes on without the view.
// Exit codes: 0 closed or the stream ended, 2 no display or a malformed stream.

#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/highgui.hpp>

#include "heed/view/stream.h"

int main(int argc, char** argv) {
  CLI::App app{"heed-view: the live view window of heed (started by heed ... --view)"};
  std::string title = "heed";
  app.add_option("--title", title, "Window title")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  const std::string no_display = heed::view::NoDisplayReason();
  if (!no_display.empty()) {
    std::fprintf(stderr, "heed-view: %s\n", no_display.c_str());
    return 2;
  }
  if (isatty(STDIN_FILENO)) {
    std::fprintf(stderr,
                 "heed-view: expected a view stream on standard input; start it with "
                 "`heed run|live|replay --view`\n");
    return 2;
  }
  try {
    cv::namedWindow(title, cv::WINDOW_AUTOSIZE);
    cv::Mat frame;
    long shown = 0;
    bool closed = false;
    while (!closed && heed::view::ReadViewFrame(STDIN_FILENO, &frame)) {
      cv::imshow(title, frame);
      ++shown;
      const int key = cv::waitKey(1);
      closed = key == 'q' || key == 27 || cv::getWindowProperty(title, cv::WND_PROP_VISIBLE) < 1;
    }
    std::fprintf(stderr, "heed-view: showed %ld frames%s\n", shown,
                 closed ? ", window closed" : "");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "heed-view: %s\n", e.what());
    return 2;
  }
  return 0;
}
