// experiment_html.cpp — report.html: tables, inline SVG plots, the scene data and its viewer.
#include "server/experiment/experiment_html.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "server/experiment/experiment_report.h"
#include "server/experiment/roc_svg.h"

namespace graspd {
namespace {

constexpr std::size_t kMaxPointsPerPose = 4000;

// "can and drill", "a, b and c".
std::string listed(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return out;
}

std::string escape_html(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

// Text placed inside <script>: "</" could end the element early.
std::string script_safe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3))
    text.replace(at, 2, "<\\/");
  return text;
}

std::string fixed(double value, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

// {"clouds": [{object, pose, points: [x, y, z, …]}], "attempts": [{set, cloud, p, x, y, o}]}
// with the effector's approach axis x and closing axis y; clouds are shared by the angle sets.
std::string scene_json(const ExperimentRun& run) {
  std::ostringstream json;
  json << "{\"clouds\":[";
  const SweepPlan& first = run.data.front().plan;
  for (std::size_t c = 0; c < first.poses.size(); ++c) {
    const PlannedPose& pose = first.poses[c];
    json << (c ? "," : "") << "{\"object\":\"" << pose.object << "\",\"pose\":\"" << pose.pose_name
         << "\",\"points\":[";
    const auto n = static_cast<std::size_t>(pose.cloud->points.cols());
    const std::size_t step =
        n > kMaxPointsPerPose ? (n + kMaxPointsPerPose - 1) / kMaxPointsPerPose : 1;
    bool comma = false;
    for (std::size_t i = 0; i < n; i += step)
      for (int k = 0; k < 3; ++k) {
        json << (comma ? "," : "") << fixed(pose.cloud->points(k, static_cast<Eigen::Index>(i)), 4);
        comma = true;
      }
    json << "]}";
  }
  json << "],\"attempts\":[";
  bool comma = false;
  for (const AngleSetData& set : run.data)
    for (std::size_t a = 0; a < set.records.size(); ++a) {
      const GraspRecord& r = set.records[a];
      const Eigen::Matrix3f axes = effector_axes(r.normal, r.roll_deg);
      const char outcome = r.outcome == GraspOutcome::success  ? 's'
                           : r.outcome == GraspOutcome::failed ? 'f'
                                                               : 'u';
      json << (comma ? "," : "") << "{\"set\":\"" << set.name
           << "\",\"cloud\":" << set.plan.attempt_pose[a] << ",\"p\":[" << fixed(r.point.x(), 4)
           << ',' << fixed(r.point.y(), 4) << ',' << fixed(r.point.z(), 4) << "],\"x\":["
           << fixed(axes(0, 0), 3) << ',' << fixed(axes(1, 0), 3) << ',' << fixed(axes(2, 0), 3)
           << "],\"y\":[" << fixed(axes(0, 1), 3) << ',' << fixed(axes(1, 1), 3) << ','
           << fixed(axes(2, 1), 3) << "],\"o\":\"" << outcome << "\"}";
      comma = true;
    }
  json << "]}";
  return json.str();
}

std::string read_three_js(std::string& why_not) {
  std::ifstream in(three_js_path(), std::ios::binary);
  if (!in) {
    why_not = "three.js was not vendored into this build (" + three_js_path() +
              " is missing: CMake fetches it with npm at configure time)";
    return {};
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string tables_html(const ExperimentRun& run) {
  std::ostringstream html;
  html << "<h2>Results</h2><p>AUC of the held-out object's attempts ranked by the SVM's decision "
          "value, with a bootstrap 95% interval. Accuracy, TPR, FPR and precision at decision "
          "value 0.</p>";
  for (const ExperimentResult& result : run.results) {
    html << "<h3>" << escape_html(result.spec.name) << ": train on " << result.spec.train_angles
         << " angles, test on " << result.spec.test_angles << " angles</h3><div class=\"pair\">"
         << roc_svg(result, plotted_rows())
         << "<table><tr><th>features</th><th>AUC</th><th>95% CI</th><th>train (succ.)</th>"
            "<th>test (succ.)</th><th>C</th><th>γ</th><th>CV AUC</th><th>acc.</th><th>TPR</th>"
            "<th>FPR</th><th>prec.</th><th>top-3 succ.</th></tr>";
    for (const RowResult& row : result.rows)
      html << "<tr><td>" << escape_html(row.row) << (row.roc.constant_scores ? " ⚠ constant" : "")
           << "</td><td>" << fixed(row.roc.auc, 3) << "</td><td>" << fixed(row.auc_ci.lower, 3)
           << "–" << fixed(row.auc_ci.upper, 3) << "</td><td>" << row.n_train << " ("
           << row.train_successes << ")</td><td>" << row.n_test << " (" << row.test_successes
           << ")</td><td>" << row.search.best.c << "</td><td>" << row.search.best.gamma
           << "</td><td>" << fixed(row.search.best.mean_auc, 3) << "</td><td>"
           << fixed(row.at_threshold.accuracy, 2) << "</td><td>"
           << fixed(row.at_threshold.true_positive_rate, 2) << "</td><td>"
           << fixed(row.at_threshold.false_positive_rate, 2) << "</td><td>"
           << fixed(row.at_threshold.precision, 2) << "</td><td>" << row.top.picked_successes << "/"
           << row.top.picked << "</td></tr>";
    html << "</table></div>";
    if (!result.rows.empty()) {
      const TopPicks& t = result.rows.front().top;
      html << "<p>Top-3: the model as a grasp planner, the success of its 3 best-scored "
              "candidates on each test pose (unfeasible ones included); picking at random "
              "succeeds at "
           << t.candidate_successes << "/" << t.candidates << ".</p>";
    }
  }
  return html.str();
}

// First thing on the page: console errors and uncaught exceptions are counted on <html>, so
// a headless check can see them in the DOM.
const char* const kErrorRecorder = R"JS(
(() => {
  const errors = [];
  const record = text => {
    errors.push(String(text));
    document.documentElement.dataset.consoleErrors = JSON.stringify(errors);
  };
  const original = console.error.bind(console);
  console.error = (...args) => { record(args.join(' ')); original(...args); };
  window.addEventListener('error', e => record(e.message));
  window.addEventListener('unhandledrejection', e => record(e.reason));
})();
)JS";

// The viewer: a pose picker, an angle-set picker, drag to turn, wheel to zoom.
const char* const kViewerScript = R"JS(
const status = document.getElementById('status');
window.addEventListener('error', e => { status.textContent = 'error: ' + e.message; });
(async () => {
  const source = document.getElementById('three-module');
  if (!source) { status.textContent = 'no 3D view: ' + document.body.dataset.why; return; }
  const THREE = await import(URL.createObjectURL(new Blob([source.textContent],
                                                          {type: 'text/javascript'})));
  const scene = JSON.parse(document.getElementById('scene-data').textContent);
  const view = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({antialias: true});
  renderer.setSize(view.clientWidth, view.clientHeight);
  view.appendChild(renderer.domElement);
  const camera = new THREE.PerspectiveCamera(40, view.clientWidth / view.clientHeight, 0.01, 20);
  const world = new THREE.Scene();
  world.background = new THREE.Color(0xffffff);
  const colours = {s: 0x1a9641, f: 0xd7191c, u: 0x999999};
  const posePick = document.getElementById('pose'), setPick = document.getElementById('set');
  scene.clouds.forEach((c, i) => posePick.add(new Option(c.object + ' ' + c.pose, i)));
  let centre = new THREE.Vector3(), radius = 0.3, yaw = 0.6, pitch = 0.5;
  function place() {
    const d = radius * 4.5;
    camera.position.set(centre.x + d * Math.cos(pitch) * Math.cos(yaw),
                        centre.y + d * Math.cos(pitch) * Math.sin(yaw),
                        centre.z + d * Math.sin(pitch));
    camera.up.set(0, 0, 1);
    camera.lookAt(centre);
    renderer.render(world, camera);
  }
  function show() {
    world.clear();
    const cloud = scene.clouds[Number(posePick.value)];
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(cloud.points, 3));
    geometry.computeBoundingSphere();
    centre = geometry.boundingSphere.center.clone();
    radius = Math.max(geometry.boundingSphere.radius, 0.05);
    world.add(new THREE.Points(geometry, new THREE.PointsMaterial({color: 0x3366aa, size: 0.002})));
    const lines = {s: [], f: [], u: []};
    let shown = 0;
    for (const a of scene.attempts) {
      if (a.cloud !== Number(posePick.value) || (setPick.value !== 'all' && a.set !== setPick.value))
        continue;
      const p = new THREE.Vector3(...a.p), x = new THREE.Vector3(...a.x), y = new THREE.Vector3(...a.y);
      const half = 0.015, finger = 0.025, wrist = 0.02;
      const tipA = p.clone().addScaledVector(y, half), tipB = p.clone().addScaledVector(y, -half);
      const baseA = tipA.clone().addScaledVector(x, -finger), baseB = tipB.clone().addScaledVector(x, -finger);
      const palm = p.clone().addScaledVector(x, -finger), end = palm.clone().addScaledVector(x, -wrist);
      lines[a.o].push(tipA, baseA, tipB, baseB, baseA, baseB, palm, end);
      ++shown;
    }
    for (const o of Object.keys(lines)) {
      if (!lines[o].length) continue;
      const g = new THREE.BufferGeometry().setFromPoints(lines[o]);
      world.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({color: colours[o]})));
    }
    place();
    status.textContent = 'ok: ' + cloud.points.length / 3 + ' points, ' + shown + ' grasps';
  }
  posePick.onchange = show;
  setPick.onchange = show;
  let drag = null;
  renderer.domElement.addEventListener('pointerdown', e => { drag = [e.clientX, e.clientY]; });
  window.addEventListener('pointerup', () => { drag = null; });
  window.addEventListener('pointermove', e => {
    if (!drag) return;
    yaw -= (e.clientX - drag[0]) * 0.01;
    pitch = Math.max(-1.5, Math.min(1.5, pitch + (e.clientY - drag[1]) * 0.01));
    drag = [e.clientX, e.clientY];
    place();
  });
  renderer.domElement.addEventListener('wheel', e => {
    e.preventDefault();
    radius *= Math.exp(e.deltaY * 0.001);
    place();
  }, {passive: false});
  show();
})().catch(e => { status.textContent = 'error: ' + e; });
)JS";

}  // namespace

std::string three_js_path() {
  if (const char* path = std::getenv("GRASPD_THREE_JS"); path && *path) return path;
  return GRASPD_THREE_JS;
}

std::string experiment_html(const ExperimentRun& run) {
  std::string why_not;
  const std::string three = read_three_js(why_not);
  std::ostringstream html;
  html << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       << "<title>graspd experiment: " << escape_html(run.configuration) << "</title>"
       << "<script>" << kErrorRecorder << "</script><style>"
       << "body{font-family:sans-serif;margin:24px;max-width:1300px}"
          "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;"
          "padding:3px 6px;text-align:right}td:first-child{text-align:left}"
          ".pair{display:flex;gap:16px;align-items:flex-start;flex-wrap:wrap}"
          "#view{width:900px;height:560px;border:1px solid #ccc}"
          ".key span{display:inline-block;width:12px;height:12px;margin:0 4px 0 12px}"
       << "</style></head><body data-why=\"" << escape_html(why_not) << "\">\n"
       << "<h1>graspd experiment: " << escape_html(run.configuration) << " configuration</h1>"
       << "<p>Object set <code>" << escape_html(run.object_set) << "</code>, seed " << run.seed
       << ", sensor noise " << (run.noise ? "on" : "off") << ". Trained on "
       << escape_html(listed(run.options.train_objects)) << ", tested on "
       << escape_html(listed(run.options.test_objects))
       << ". Every number is in "
          "<code>results.json</code>; the data set is <code>attempts.csv</code> and "
          "<code>features/</code>.</p>\n<h2>Sensed clouds and attempted grasps</h2>"
       << "<p>Object <select id=\"pose\"></select> angle set <select id=\"set\">"
          "<option value=\"all\">all</option>";
  for (const AngleSetData& set : run.data)
    html << "<option value=\"" << escape_html(set.name) << "\">" << escape_html(set.name)
         << "</option>";
  html << "</select> <span class=\"key\"><span style=\"background:#1a9641\"></span>success"
          "<span style=\"background:#d7191c\"></span>failed<span style=\"background:#999\">"
          "</span>unfeasible</span> — drag to turn, wheel to zoom. <b id=\"status\">loading"
          "</b></p><div id=\"view\"></div>\n"
       << tables_html(run) << "\n<script type=\"application/json\" id=\"scene-data\">"
       << script_safe(scene_json(run)) << "</script>\n";
  if (!three.empty())
    html << "<script type=\"text/plain\" id=\"three-module\">" << script_safe(three)
         << "</script>\n";
  html << "<script>" << kViewerScript << "</script>\n</body></html>\n";
  return html.str();
}

}  // namespace graspd
