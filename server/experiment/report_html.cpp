// report_html.cpp — see report_html.h.
#include "server/experiment/report_html.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace graspd {
namespace {

constexpr std::size_t kMaxPointsPerPose = 4000;

// Text placed inside <script>: "</" could end the element early.
std::string script_safe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3))
    text.replace(at, 2, "<\\/");
  return text;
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

// The viewer: a pose picker, a group picker (both may be set by the URL's fragment), drag to
// turn, wheel to zoom.
const char* const kViewerScript = R"JS(
const status = document.getElementById('status');
window.addEventListener('error', e => { status.textContent = 'error: ' + e.message; });
(async () => {
  const source = document.getElementById('three-module');
  const view = document.getElementById('view');
  if (!source) { status.textContent = 'no 3D view: ' + view.dataset.why; return; }
  const THREE = await import(URL.createObjectURL(new Blob([source.textContent],
                                                          {type: 'text/javascript'})));
  const scene = JSON.parse(document.getElementById('scene-data').textContent);
  const renderer = new THREE.WebGLRenderer({antialias: true});
  renderer.setSize(view.clientWidth, view.clientHeight);
  view.appendChild(renderer.domElement);
  const camera = new THREE.PerspectiveCamera(40, view.clientWidth / view.clientHeight, 0.01, 20);
  const world = new THREE.Scene();
  world.background = new THREE.Color(0xffffff);
  const colours = {s: 0x1a9641, f: 0xd7191c, u: 0x999999, k: 0x222222, bar: 0xe07000};
  const posePick = document.getElementById('pose'), setPick = document.getElementById('set');
  scene.clouds.forEach((c, i) => posePick.add(new Option(c.object + ' ' + c.pose, i)));
  // report.html#object=hammer&pose=upright&set=model:dch selects what is shown (a headless
  // screenshot of each pose needs no clicks).
  const wanted = new URLSearchParams(location.hash.slice(1));
  const match = scene.clouds.findIndex(c =>
      (!wanted.has('object') || c.object === wanted.get('object')) &&
      (!wanted.has('pose') || c.pose === wanted.get('pose')));
  if (match >= 0) posePick.value = String(match);
  if (wanted.has('set') && [...setPick.options].some(o => o.value === wanted.get('set')))
    setPick.value = wanted.get('set');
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
    const shown = scene.attempts.filter(a => a.cloud === Number(posePick.value) &&
                                             (setPick.value === 'all' || a.set === setPick.value));
    // A few grasps (a planner's picks) are drawn as grippers; many as one approach line per
    // grasp point with a fan of its rolls (each a bar along the direction the fingers close, coloured by
    // its outcome), so that the rolls at one point do not tangle.
    const lines = {s: [], f: [], u: [], k: [], bar: []};
    const points = new Map();
    const grippers = shown.length <= 12;
    for (const a of shown) {
      const p = new THREE.Vector3(...a.p), x = new THREE.Vector3(...a.x), y = new THREE.Vector3(...a.y);
      if (grippers) {
        const half = 0.015, finger = 0.025, wrist = 0.02;
        const tipA = p.clone().addScaledVector(y, half), tipB = p.clone().addScaledVector(y, -half);
        const baseA = tipA.clone().addScaledVector(x, -finger), baseB = tipB.clone().addScaledVector(x, -finger);
        const palm = p.clone().addScaledVector(x, -finger), end = palm.clone().addScaledVector(x, -wrist);
        lines[a.o].push(tipA, baseA, tipB, baseB, baseA, baseB, palm, end);
        continue;
      }
      const key = a.p.join(',');
      if (!points.has(key)) {
        points.set(key, true);
        lines.k.push(p.clone().addScaledVector(x, -0.035), p);
      }
      const front = p.clone().addScaledVector(x, -0.003);
      lines[a.o].push(front.clone().addScaledVector(y, 0.012), front.clone().addScaledVector(y, -0.012));
    }
    // A 5 cm scale bar with end ticks, along x at the cloud's lowest corner.
    const box = new THREE.Box3().setFromBufferAttribute(geometry.getAttribute('position'));
    const o = box.min.clone(), bar = o.clone().add(new THREE.Vector3(0.05, 0, 0));
    const tick = new THREE.Vector3(0, 0, 0.005);
    lines.bar.push(o, bar, o.clone().sub(tick), o.clone().add(tick), bar.clone().sub(tick),
                 bar.clone().add(tick));
    for (const c of Object.keys(lines)) {
      if (!lines[c].length) continue;
      const g = new THREE.BufferGeometry().setFromPoints(lines[c]);
      world.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({color: colours[c]})));
    }
    place();
    status.textContent = 'ok: ' + cloud.points.length / 3 + ' points, ' + shown.length + ' grasps' +
        (grippers ? ' as grippers' : ' at ' + points.size + ' points, rolls as fans');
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

// {"clouds": [{object, pose, points: [x, y, z, …]}], "attempts": [{set, cloud, p, x, y, o}]}
// with the effector's approach axis x and closing axis y.
std::string scene_json(const std::vector<SceneCloud>& clouds,
                       const std::vector<SceneGrasp>& grasps) {
  std::ostringstream json;
  json << "{\"clouds\":[";
  for (std::size_t c = 0; c < clouds.size(); ++c) {
    const PointCloud& cloud = *clouds[c].cloud;
    json << (c ? "," : "") << "{\"object\":\"" << clouds[c].object << "\",\"pose\":\""
         << clouds[c].pose << "\",\"points\":[";
    const auto n = static_cast<std::size_t>(cloud.points.cols());
    const std::size_t step =
        n > kMaxPointsPerPose ? (n + kMaxPointsPerPose - 1) / kMaxPointsPerPose : 1;
    bool comma = false;
    for (std::size_t i = 0; i < n; i += step)
      for (int k = 0; k < 3; ++k) {
        json << (comma ? "," : "") << decimal(cloud.points(k, static_cast<Eigen::Index>(i)), 4);
        comma = true;
      }
    json << "]}";
  }
  json << "],\"attempts\":[";
  for (std::size_t a = 0; a < grasps.size(); ++a) {
    const SceneGrasp& g = grasps[a];
    const Eigen::Matrix3f axes = effector_axes(g.normal, g.roll_deg);
    const char outcome = g.outcome == GraspOutcome::success  ? 's'
                         : g.outcome == GraspOutcome::failed ? 'f'
                                                             : 'u';
    json << (a ? "," : "") << "{\"set\":\"" << g.group << "\",\"cloud\":" << g.cloud << ",\"p\":["
         << decimal(g.point.x(), 4) << ',' << decimal(g.point.y(), 4) << ','
         << decimal(g.point.z(), 4) << "],\"x\":[" << decimal(axes(0, 0), 3) << ','
         << decimal(axes(1, 0), 3) << ',' << decimal(axes(2, 0), 3) << "],\"y\":["
         << decimal(axes(0, 1), 3) << ',' << decimal(axes(1, 1), 3) << ',' << decimal(axes(2, 1), 3)
         << "],\"o\":\"" << outcome << "\"}";
  }
  json << "]}";
  return json.str();
}

}  // namespace

std::string three_js_path() {
  if (const char* path = std::getenv("GRASPD_THREE_JS"); path && *path) return path;
  return GRASPD_THREE_JS;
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

// "can and drill", "a, b and c".
std::string listed(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return out;
}

std::string decimal(double value, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

std::string report_page_start(const std::string& title) {
  return "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
         escape_html(title) + "</title><script>" + kErrorRecorder +
         "</script><style>"
         "body{font-family:sans-serif;margin:24px;max-width:1300px}"
         "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;"
         "padding:3px 6px;text-align:right}td:first-child{text-align:left}"
         ".pair{display:flex;gap:16px;align-items:flex-start;flex-wrap:wrap}"
         "#view{width:900px;height:560px;border:1px solid #ccc}"
         ".key span{display:inline-block;width:12px;height:12px;margin:0 4px 0 12px}"
         "</style></head><body>\n";
}

std::string scene_view_html(const std::vector<SceneCloud>& clouds,
                            const std::vector<SceneGrasp>& grasps, const std::string& heading,
                            const std::string& group_label, const std::vector<std::string>& groups,
                            bool all_choice) {
  std::string why_not;
  const std::string three = read_three_js(why_not);
  std::ostringstream html;
  html << "<h2>" << escape_html(heading) << "</h2><p>Object <select id=\"pose\"></select> "
       << escape_html(group_label) << " <select id=\"set\">";
  if (all_choice) html << "<option value=\"all\">all</option>";
  for (const std::string& group : groups)
    html << "<option value=\"" << escape_html(group) << "\">" << escape_html(group) << "</option>";
  html << "</select> <span class=\"key\"><span style=\"background:#1a9641\"></span>success"
          "<span style=\"background:#d7191c\"></span>failed<span style=\"background:#999\">"
          "</span>unfeasible</span>; the orange bar is 5 cm — drag to turn, wheel to zoom. "
          "<b id=\"status\">loading"
          "</b></p><div id=\"view\" data-why=\""
       << escape_html(why_not) << "\"></div>\n<script type=\"application/json\" id=\"scene-data\">"
       << script_safe(scene_json(clouds, grasps)) << "</script>\n";
  if (!three.empty())
    html << "<script type=\"text/plain\" id=\"three-module\">" << script_safe(three)
         << "</script>\n";
  html << "<script>" << kViewerScript << "</script>\n";
  return html.str();
}

}  // namespace graspd
