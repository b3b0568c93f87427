// headless_browser.h — Chromium in headless mode, for what only a browser draws well: PNG
// copies of the SVG plots, and the page checks of report.html in the tests.
//
// Chromium is found as $GRASPD_CHROMIUM, else `chromium` or `chromium-browser` on PATH. Each
// call starts a fresh browser with its own temporary profile (so calls may run in parallel),
// software WebGL (SwiftShader), no sandbox (CI runs as root), and a time limit; its output is
// discarded. Blocking; thread-safe.
#pragma once

#include <string>

namespace graspd {

// The browser's path, or "" when there is none.
std::string find_chromium();

struct BrowserResult {
  bool ok = false;
  std::string error;  // why not, when !ok
  std::string dom;    // the page's DOM after loading and running its scripts (dump_dom)
};

// Screenshots `file` (a local path) at width × height pixels into `png`, after up to
// `budget_ms` of virtual time for its scripts.
BrowserResult screenshot(const std::string& file, const std::string& png, int width, int height,
                         int budget_ms = 5000, double timeout_s = 60.0);

// Loads `file`, lets its scripts run for up to `budget_ms` of virtual time, returns the DOM.
BrowserResult dump_dom(const std::string& file, int budget_ms = 8000, double timeout_s = 60.0);

}  // namespace graspd
