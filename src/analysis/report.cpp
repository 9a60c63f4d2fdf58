#include "analysis/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>

namespace afterglow::analysis {

namespace fs = std::filesystem;

// 20 lines of base64 are simpler than a dependency for it.
std::string base64(const std::vector<uint8_t>& in) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    for (size_t i = 0; i < in.size(); i += 3) {
        uint32_t v = uint32_t(in[i]) << 16 | (i + 1 < in.size() ? uint32_t(in[i + 1]) << 8 : 0) | (i + 2 < in.size() ? in[i + 2] : 0);
        out += t[(v >> 18) & 63];
        out += t[(v >> 12) & 63];
        out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
        out += i + 2 < in.size() ? t[v & 63] : '=';
    }
    return out;
}

bool severalScenes(const StudyReport& r) {
    return std::any_of(r.entries.begin(), r.entries.end(), [&](const StudyEntry& e) { return e.scene != r.entries.front().scene; });
}

std::string viewName(const StudyEntry& e, bool severalScenes) {
    return severalScenes ? std::filesystem::path(e.scene).stem().string() + " · " + e.camera : e.camera;
}

static Json finite(double v) { return std::isfinite(v) ? Json(v) : Json("inf"); }

Json toJson(const StudyReport& r) {
    Json j;
    j["scene"] = r.scene;
    j["commit"] = r.commit;
    j["device"] = r.device;
    j["driver"] = r.driver;
    j["command"] = r.commandLine;
    j["date"] = r.date;
    j["timing"] = r.timing;
    j["width"] = r.width;
    j["height"] = r.height;
    j["flip_pixels_per_degree"] = r.pixelsPerDegree;
    Json entries = Json::array();
    for (const StudyEntry& e : r.entries) {
        Json p = Json::array();
        for (const PassCost& c : e.passes) p.push_back({{"name", c.name}, {"ms", c.ms}});
        entries.push_back({{"scene", e.scene},
                           {"camera", e.camera},
                           {"name", e.name},
                           {"group", e.group},
                           {"reference", e.reference},
                           {"psnr_db", finite(e.psnr)},
                           {"ssim", e.ssim},
                           {"flip", e.flip},
                           {"gpu_ms", e.gpuMs},
                           {"passes", p},
                           {"settings", e.settings}});
    }
    j["entries"] = entries;
    Json skipped = Json::array();
    for (const auto& [file, error] : r.skipped) skipped.push_back({{"file", file}, {"error", error}});
    j["skipped_scenes"] = skipped;
    Json summary = Json::array();
    for (const FamilySummary& f : summarize(r)) {
        Json methods = Json::array();
        for (const MethodSummary& m : f.methods) {
            Json byScene = Json::object();
            for (const auto& [scene, err] : m.byScene) byScene[scene] = finite(err);
            methods.push_back(
                {{"name", m.name}, {"error", finite(m.error)}, {"cost_ms", finite(m.costMs)}, {"pareto", m.pareto}, {"by_scene", byScene}});
        }
        summary.push_back(
            {{"family", f.family}, {"reference", f.reference}, {"error", f.errorName}, {"cost", f.costName}, {"methods", methods}});
    }
    j["summary"] = summary;
    Json temporal = Json::array();
    for (const TemporalRow& t : r.temporal)
        temporal.push_back({{"scene", t.scene},
                            {"camera", t.camera},
                            {"method", t.method},
                            {"error", t.error},
                            {"flip", t.flip},
                            {"flicker", t.flicker},
                            {"ghosting", t.ghosting},
                            {"gpu_ms", t.gpuMs},
                            {"settings", t.settings}});
    j["temporal"] = {
        {"frames", r.temporalFrames}, {"measured_frames", r.temporalMeasured}, {"path", r.temporalPath}, {"methods", temporal}};
    return j;
}

// A number an entry's settings carry (the AO part's bias, MAE, AO ms), NaN when absent.
static double setting(const StudyEntry& e, const char* key) {
    return e.settings.is_object() && e.settings.contains(key) && e.settings[key].is_number() ? e.settings[key].get<double>() : NAN;
}

namespace {

// The families measured against a ground truth: the entries' group, and which of an entry's
// numbers is the method's own cost (the whole frame's where the method is the frame).
struct FamilySpec {
    const char *family, *group, *reference, *costKey, *costName;
};
const FamilySpec kFamilies[] = {
    {"anti-aliasing", "aa", "the frame supersampled 4×4", "", "frame ms"},
    {"reflections", "ssr_vs_ray_traced", "Embree ray-traced reflections (reflective pixels)", "", "frame ms"},
    {"ambient occlusion", "ao_vs_ray_traced", "Embree ray-traced AO (pixels with a surface)", "ao_ms", "AO ms"},
    {"depth of field", "dof_vs_accumulated", "the mean of many pinhole renders over the aperture", "effect_ms", "effect ms"},
    {"motion blur", "motion_blur_vs_accumulated", "the mean of many renders over the shutter", "effect_ms", "effect ms"},
};

struct Mean {
    double sum = 0;
    int n = 0;
    void add(double v) { sum += v, ++n; }
    double get() const { return n ? sum / n : NAN; }
};

// Each method's means over every view, and per scene, in the order the methods first appear.
struct Accumulator {
    std::vector<std::string> order;
    std::map<std::string, Mean> error, cost;
    std::map<std::string, std::map<std::string, Mean>> byScene;
    void add(const std::string& method, const std::string& sceneFile, double err, double costMs) {
        if (!error.count(method)) order.push_back(method);
        error[method].add(err);
        cost[method].add(costMs);
        byScene[method][fs::path(sceneFile).stem().string()].add(err);
    }
    std::vector<MethodSummary> methods() const {
        std::vector<MethodSummary> out;
        for (const std::string& m : order) {
            MethodSummary s{m, error.at(m).get(), cost.at(m).get(), {}, true};
            for (const auto& [scene, mean] : byScene.at(m)) s.byScene[scene] = mean.get();
            out.push_back(std::move(s));
        }
        // On the front: no other method is at least as cheap and as close, and better in one.
        for (MethodSummary& a : out)
            for (const MethodSummary& b : out)
                if (&a != &b && b.costMs <= a.costMs && b.error <= a.error && (b.costMs < a.costMs || b.error < a.error)) a.pareto = false;
        return out;
    }
};

}  // namespace

std::vector<FamilySummary> summarize(const StudyReport& r) {
    std::vector<FamilySummary> out;
    for (const FamilySpec& f : kFamilies) {
        Accumulator a;
        for (const StudyEntry& e : r.entries)
            // A view without one reflective pixel has no reflection to get wrong: its FLIP (a mean
            // over none) says nothing.
            if (e.group == f.group && setting(e, "reflective_pixels") != 0.0)
                a.add(e.name, e.scene, e.flip, *f.costKey ? (e.settings.contains(f.costKey) ? setting(e, f.costKey) : 0.0) : e.gpuMs);
        if (!a.order.empty()) out.push_back({f.family, f.reference, "FLIP", f.costName, a.methods()});
    }
    Accumulator t;
    for (const TemporalRow& row : r.temporal) t.add(row.method, row.scene, row.error, row.gpuMs);
    if (!t.order.empty())
        out.push_back(
            {"anti-aliasing over time", "each frame supersampled 4×4", "mean |difference| of 255", "GPU ms per frame", t.methods()});
    return out;
}

std::string toCsv(const StudyReport& r) {
    // bias and mae: the AO visibility's against the ray-traced one (empty for other entries).
    std::string s = "scene,camera,name,group,reference,psnr_db,ssim,flip,gpu_ms,bias,mae\n";
    auto opt = [](double v) { return std::isfinite(v) ? fmt::format("{:.6f}", v) : ""; };
    for (const StudyEntry& e : r.entries)
        s += fmt::format("\"{}\",{},\"{}\",{},\"{}\",{},{:.6f},{:.6f},{:.4f},{},{}\n", e.scene, e.camera, e.name, e.group, e.reference,
                         std::isfinite(e.psnr) ? fmt::format("{:.4f}", e.psnr) : "inf", e.ssim, e.flip, e.gpuMs, opt(setting(e, "bias")),
                         opt(setting(e, "mae")));
    return s;
}

namespace {

std::string esc(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '<') o += "&lt;";
        else if (c == '>') o += "&gt;";
        else if (c == '&') o += "&amp;";
        else if (c == '"') o += "&quot;";
        else o += c;
    }
    return o;
}

std::string dataUri(const Image& img) { return img.empty() ? "" : "data:image/png;base64," + base64(encodePng(img)); }

// Horizontal bar chart as inline SVG.
std::string barChart(const std::string& title, const std::vector<std::pair<std::string, double>>& bars, const std::string& unit) {
    double maxv = 0;
    for (auto& b : bars) maxv = std::max(maxv, std::isfinite(b.second) ? b.second : 0.0);
    if (maxv <= 0) maxv = 1;
    const int rowH = 18, labelW = 190, barW = 360;
    int h = int(bars.size()) * rowH + 28;
    std::string s = fmt::format(
        "<svg class=\"chart\" width=\"{}\" height=\"{}\" xmlns=\"http://www.w3.org/2000/svg\">"
        "<text x=\"0\" y=\"14\" font-weight=\"bold\">{}</text>",
        labelW + barW + 90, h, esc(title));
    for (size_t i = 0; i < bars.size(); ++i) {
        double v = std::isfinite(bars[i].second) ? bars[i].second : 0.0;
        int y = 22 + int(i) * rowH;
        s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\" font-size=\"12\">{}</text>", labelW - 6, y + 12, esc(bars[i].first));
        s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{:.1f}\" height=\"{}\" fill=\"#c2497a\"/>", labelW, y + 2, barW * v / maxv,
                         rowH - 5);
        s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" font-size=\"11\">{:.4g} {}</text>", labelW + barW * v / maxv + 4, y + 12, v, unit);
    }
    return s + "</svg>";
}

// Points (label, x, y) on linear axes from 0, as inline SVG: one method per point. `front`: the
// points on a Pareto front, drawn dark and joined by a line in order of x.
std::string scatterChart(const std::string& title, const std::vector<std::tuple<std::string, double, double>>& points,
                         const std::string& xLabel, const std::string& yLabel, const std::vector<bool>& front = {}) {
    double maxX = 1e-9, maxY = 1e-9;
    for (auto& [label, x, y] : points) {
        maxX = std::max(maxX, x);
        maxY = std::max(maxY, y);
    }
    const int w = 520, h = 320, left = 50, bottom = 40, top = 24, right = 150;
    auto px = [&](double x) { return left + (w - left - right) * x / (maxX * 1.05); };
    auto py = [&](double y) { return h - bottom - (h - bottom - top) * y / (maxY * 1.1); };
    std::string s = fmt::format(
        "<svg class=\"chart\" width=\"{0}\" height=\"{1}\" xmlns=\"http://www.w3.org/2000/svg\">"
        "<text x=\"0\" y=\"14\" font-weight=\"bold\">{2}</text>"
        "<line x1=\"{3}\" y1=\"{4}\" x2=\"{5}\" y2=\"{4}\" stroke=\"#888\"/><line x1=\"{3}\" y1=\"{6}\" x2=\"{3}\" y2=\"{4}\" "
        "stroke=\"#888\"/>"
        "<text x=\"{5}\" y=\"{7}\" font-size=\"11\" text-anchor=\"end\">{8} (0–{9:.3g})</text>"
        "<text x=\"4\" y=\"{6}\" font-size=\"11\">{10} (0–{11:.3g})</text>",
        w, h, esc(title), left, h - bottom, w - right, top, h - bottom + 16, esc(xLabel), maxX * 1.05, esc(yLabel), maxY * 1.1);
    std::vector<std::pair<double, double>> line;
    for (size_t i = 0; i < points.size(); ++i)
        if (i < front.size() && front[i]) line.emplace_back(std::get<1>(points[i]), std::get<2>(points[i]));
    std::sort(line.begin(), line.end());
    if (line.size() > 1) {
        s += "<polyline fill=\"none\" stroke=\"#2b6cb0\" stroke-width=\"1.5\" points=\"";
        for (auto [x, y] : line) s += fmt::format("{:.1f},{:.1f} ", px(x), py(y));
        s += "\"/>";
    }
    for (size_t i = 0; i < points.size(); ++i) {
        auto& [label, x, y] = points[i];
        s += fmt::format(
            "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"{}\"/><text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\">{}</text>", px(x),
            py(y), i < front.size() && front[i] ? "#2b6cb0" : "#c2497a", px(x) + 6, py(y) + 4, esc(label));
    }
    return s + "</svg>";
}

std::string temporalSection(const StudyReport& r) {
    if (r.temporal.empty()) return "";
    std::string h = fmt::format(
        "<h2>Stability over time</h2><p>Each anti-aliasing method along {} frames ({}), measured over the last {}, each frame "
        "against the same frame supersampled 4×4. <b>error</b>: mean |difference| (of 255); <b>flicker</b>: mean per-pixel luma "
        "change between consecutive frames beyond the reference's own change (of 255); <b>ghosting</b>: mean |difference| over "
        "the pixels the reference marks as newly uncovered (motion off screen, or a previous pixel that moved otherwise). "
        "Temporal methods carry their history from frame to frame.</p>",
        r.temporalFrames, esc(r.temporalPath), r.temporalMeasured);
    h += "<table><tr><th>method</th><th>error</th><th>FLIP</th><th>flicker</th><th>ghosting</th><th>GPU ms</th></tr>";
    std::vector<std::tuple<std::string, double, double>> err, flick;
    const bool several = std::any_of(r.temporal.begin(), r.temporal.end(), [&](const TemporalRow& t) {
        return t.scene != r.temporal.front().scene || t.camera != r.temporal.front().camera;
    });
    for (const TemporalRow& t : r.temporal) {
        const std::string method = several ? fmt::format("{} · {}: {}", fs::path(t.scene).stem().string(), t.camera, t.method) : t.method;
        h += fmt::format("<tr><td>{}</td><td>{:.3f}</td><td>{:.4f}</td><td>{:.3f}</td><td>{:.3f}</td><td>{:.3f}</td></tr>", esc(method),
                         t.error, t.flip, t.flicker, t.ghosting, t.gpuMs);
        err.emplace_back(method, t.gpuMs, t.error);
        flick.emplace_back(method, t.gpuMs, t.flicker);
    }
    return h + "</table><div class=\"grid\">" + scatterChart("error vs cost", err, "GPU ms", "error") +
           scatterChart("flicker vs cost", flick, "GPU ms", "flicker") + "</div>";
}

bool isAoGroup(const std::string& g) { return g.rfind("ao_", 0) == 0; }

// A family's methods by scene: each method's mean error there, the lowest of each column bold.
std::string familyTable(const FamilySummary& f) {
    std::vector<std::string> scenes;
    for (const MethodSummary& m : f.methods)
        for (const auto& [scene, err] : m.byScene)
            if (std::find(scenes.begin(), scenes.end(), scene) == scenes.end()) scenes.push_back(scene);
    std::sort(scenes.begin(), scenes.end());
    std::map<std::string, double> best;
    for (const MethodSummary& m : f.methods)
        for (const auto& [scene, err] : m.byScene)
            if (!best.count(scene) || err < best[scene]) best[scene] = err;
    std::string h =
        fmt::format("<table><tr><th>method</th><th>{} (mean)</th><th>{}</th><th>Pareto</th>", esc(f.errorName), esc(f.costName));
    for (const std::string& s : scenes) h += "<th>" + esc(s) + "</th>";
    h += "</tr>";
    for (const MethodSummary& m : f.methods) {
        h += fmt::format("<tr><td>{}</td><td>{:.4f}</td><td>{:.3f}</td><td>{}</td>", esc(m.name), m.error, m.costMs, m.pareto ? "●" : "");
        for (const std::string& s : scenes) {
            auto it = m.byScene.find(s);
            if (it == m.byScene.end()) h += "<td>–</td>";
            else {
                const bool lowest = it->second == best[s];
                h += fmt::format("<td>{}{:.4f}{}</td>", lowest ? "<b>" : "", it->second, lowest ? "</b>" : "");
            }
        }
        h += "</tr>";
    }
    return h + "</table>";
}

// Every family of methods with a ground truth, over every scene and camera of the study.
std::string summarySection(const StudyReport& r) {
    std::vector<FamilySummary> families = summarize(r);
    if (families.empty()) return "";
    std::string h = fmt::format(
        "<h2 id=\"summary\">Across scenes: quality against cost</h2><p>Each method measured against its ground truth, "
        "averaged over every scene and camera that ran it; the costs are from <b>{}</b> ({}) at {}×{}. A blue point is on the "
        "family's <b>Pareto front</b>: no other method is as cheap and as close. The table breaks the error down by scene "
        "(the lowest of each scene in bold): where a method wins and where it fails.</p>",
        esc(r.device), esc(r.timing), r.width, r.height);
    for (const FamilySummary& f : families) {
        std::vector<std::tuple<std::string, double, double>> points;
        std::vector<bool> front;
        for (const MethodSummary& m : f.methods) {
            points.emplace_back(m.name, m.costMs, m.error);
            front.push_back(m.pareto);
        }
        h += "<h3>" + esc(f.family) + "</h3><p>against " + esc(f.reference) + "</p><div class=\"grid\">" +
             scatterChart(f.family + ": " + f.errorName + " vs " + f.costName, points, f.costName, f.errorName, front) + "</div>" +
             familyTable(f);
    }
    return h;
}

std::string dbText(double psnr) { return std::isfinite(psnr) ? fmt::format("{:.2f}", psnr) : "∞"; }

// An image with its caption, and below it the FLIP map and |difference| when it has a reference.
std::string aoFigure(const StudyEntry& e, const std::string& caption) {
    std::string h = fmt::format("<figure><img src=\"{}\">", dataUri(e.image));
    if (!e.flipMap.empty())
        h += fmt::format("<div class=\"grid\"><img src=\"{}\" title=\"FLIP error (magma)\"><img src=\"{}\" title=\"|difference|\"></div>",
                         dataUri(e.flipMap), dataUri(e.diffMap));
    return h + "<figcaption><b>" + esc(e.name) + "</b>" + caption + "</figcaption></figure>";
}

// Each AO variant's visibility against the ray-traced one: numbers, then the maps side by side.
std::string aoVisibilityPart(const std::vector<const StudyEntry*>& cam) {
    std::string table =
        "<table><tr><th>variant</th><th>resolution</th><th>PSNR dB</th><th>FLIP</th><th>bias</th><th>MAE</th><th>AO ms</th>"
        "<th>frame ms</th></tr>";
    std::string images = "<div class=\"grid\">";
    for (const StudyEntry* e : cam) {
        if (e->group == "ao_reference") images += aoFigure(*e, ": the truth");
        if (e->group != "ao_vs_ray_traced") continue;
        std::string variant = e->settings.value("variant", std::string("?"));
        bool half = e->settings.value("half_resolution", false);
        table += fmt::format(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.4f}</td><td>{:+.4f}</td><td>{:.4f}</td><td>{:.3f}</td><td>{:.3f}</td></tr>",
            esc(variant), half ? "half" : "full", dbText(e->psnr), e->flip, setting(*e, "bias"), setting(*e, "mae"), setting(*e, "ao_ms"),
            e->gpuMs);
        images +=
            aoFigure(*e, fmt::format(": bias {:+.3f}, MAE {:.3f}; below: FLIP map, |difference|", setting(*e, "bias"), setting(*e, "mae")));
    }
    return table + "</table>" + images + "</div>";
}

// The final frame with each variant (and without AO) against the frame lit with ray-traced AO.
std::string aoFinalPart(const std::vector<const StudyEntry*>& cam) {
    std::string table = "<table><tr><th>final image</th><th>PSNR dB</th><th>SSIM</th><th>FLIP</th><th>AO ms</th><th>frame ms</th></tr>";
    std::string images = "<div class=\"grid\">";
    for (const StudyEntry* e : cam) {
        if (e->group == "ao_final_reference") images += aoFigure(*e, ": the reference");
        if (e->group != "ao_final") continue;
        double aoMs = setting(*e, "ao_ms");
        table += fmt::format("<tr><td>{}</td><td>{}</td><td>{:.4f}</td><td>{:.4f}</td><td>{}</td><td>{:.3f}</td></tr>", esc(e->name),
                             dbText(e->psnr), e->ssim, e->flip, aoMs > 0 ? fmt::format("{:.3f}", aoMs) : "–", e->gpuMs);
        images += aoFigure(*e, fmt::format(": FLIP {:.4f}, PSNR {} dB", e->flip, dbText(e->psnr)));
    }
    return table + "</table>" + images + "</div>";
}

std::string aoSection(const StudyReport& r) {
    const bool several = severalScenes(r);
    std::map<std::string, std::vector<const StudyEntry*>> byCamera;
    for (const StudyEntry& e : r.entries)
        if (isAoGroup(e.group)) byCamera[viewName(e, several)].push_back(&e);
    if (byCamera.empty()) return "";
    std::string h =
        "<h2>Ambient occlusion vs ray tracing</h2><p>Each AO variant's visibility (<code>ao.visibility</code>, R; only AO on, "
        "intensity and power 1) against Embree ray-traced AO with the scene's radius, over the pixels with a surface. Maps are "
        "grey v·255 (no transfer curve, as the debug view shows them): black is fully occluded. <b>bias</b>: mean(variant − "
        "truth), negative means too dark; <b>MAE</b>: mean |variant − truth|. <b>AO ms</b>: the <code>ao.*</code> passes; "
        "<b>frame ms</b>: the whole frame. Then the final image (the scene's chain) with each variant, and with no AO, against "
        "the final image lit with the ray-traced AO.</p>";
    for (auto& [cam, entries] : byCamera) h += "<h3>Camera " + esc(cam) + "</h3>" + aoVisibilityPart(entries) + aoFinalPart(entries);
    return h;
}

// Depth of field and motion blur against their accumulation references (app/lens_study.h).
std::string lensSection(const StudyReport& r) {
    const bool several = severalScenes(r);
    std::string rows;
    for (const StudyEntry& e : r.entries) {
        if (e.group != "dof_vs_accumulated" && e.group != "motion_blur_vs_accumulated") continue;
        auto value = [&](const char* k) { return e.settings.contains(k) ? fmt::format("{:.4f}", setting(e, k)) : std::string("–"); };
        rows += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.4f}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.3f}</td></tr>",
                            esc(viewName(e, several) + ": " + e.name), esc(e.reference), dbText(e.psnr), e.flip, value("flip_in_focus"),
                            value("flip_out_of_focus"),
                            e.settings.contains("effect_ms") ? fmt::format("{:.3f}", setting(e, "effect_ms")) : "–", e.gpuMs);
    }
    if (rows.empty()) return "";
    return "<h2>Depth of field and motion blur vs accumulation</h2><p>Each variant with only its effect on, against the mean "
           "of many renders (depth of field: the camera over the aperture disk, each view sheared to keep the focus plane; motion "
           "blur: times over the shutter interval, the camera orbiting), compared as display encodings of the HDR. <b>in focus</b>: "
           "the pixels whose circle of confusion is under a pixel across; <b>effect ms</b>: the effect's passes.</p>"
           "<table><tr><th>configuration</th><th>against</th><th>PSNR dB</th><th>FLIP</th><th>FLIP in focus</th><th>FLIP out of "
           "focus</th><th>effect ms</th><th>frame ms</th></tr>" +
           rows + "</table>";
}

}  // namespace

std::string toHtml(const StudyReport& r) {
    const bool several = severalScenes(r);
    std::string h = R"(<!doctype html><html><head><meta charset="utf-8"><title>afterglow study</title><style>
body{font-family:system-ui,sans-serif;margin:24px;color:#222;max-width:1500px}
table{border-collapse:collapse;margin:8px 0 20px}td,th{border:1px solid #ccc;padding:3px 8px;font-size:13px;text-align:right}
td:first-child,th:first-child{text-align:left}.grid{display:flex;flex-wrap:wrap;gap:14px}
figure{margin:0}figcaption{font-size:12px;max-width:340px}img{image-rendering:pixelated;display:block}
.ab{position:relative;display:inline-block}.ab img.top{position:absolute;left:0;top:0;clip-path:inset(0 50% 0 0)}
.ab input{width:100%}.chart{margin:6px 16px 6px 0}code{background:#f3f3f3;padding:1px 4px}
</style></head><body>)";
    h += "<h1>afterglow study: " + esc(r.scene) + "</h1>";
    for (const auto& [file, error] : r.skipped)
        h += "<p class=\"skipped\"><b>Skipped</b> (it failed to load; --keep-going): " + esc(error) + "</p>";
    h += fmt::format(
        "<p>{}×{} on <b>{}</b> ({}), {}. FLIP at {:.0f} pixels per degree. Timing: {}.<br>Command: <code>{}</code>, built from "
        "<code>{}</code></p>",
        r.width, r.height, esc(r.device), esc(r.driver), esc(r.date), r.pixelsPerDegree, esc(r.timing), esc(r.commandLine), esc(r.commit));
    h += "<p>Every configuration is compared with its reference: effects with the baseline (no post-processing), "
         "anti-aliasing with the same frame supersampled 16× (SSAA 4×4). Higher PSNR and SSIM, lower FLIP mean closer. "
         "Drag a slider to wipe between an image (left) and its reference (right).</p>";
    std::vector<std::string> cameras;
    for (const StudyEntry& e : r.entries)
        if (std::find(cameras.begin(), cameras.end(), viewName(e, several)) == cameras.end()) cameras.push_back(viewName(e, several));
    h += summarySection(r);
    int slider = 0;
    for (const std::string& cam : cameras) {
        h += "<h2>Camera " + esc(cam) + "</h2>";
        std::map<std::string, const StudyEntry*> byName;
        for (const StudyEntry& e : r.entries)
            if (viewName(e, several) == cam) byName[e.name] = &e;
        h +=
            "<table><tr><th>configuration</th><th>group</th><th>against</th><th>PSNR dB</th><th>SSIM</th><th>FLIP</th><th>GPU ms</th></tr>";
        std::vector<std::pair<std::string, double>> cost, err;
        for (const StudyEntry& e : r.entries) {
            if (viewName(e, several) != cam) continue;
            h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.4f}</td><td>{:.4f}</td><td>{:.3f}</td></tr>",
                             esc(e.name), e.group, esc(e.reference), std::isfinite(e.psnr) ? fmt::format("{:.2f}", e.psnr) : "∞", e.ssim,
                             e.flip, e.gpuMs);
            cost.push_back({e.name, e.gpuMs});
            if (!e.reference.empty()) err.push_back({e.name, e.flip});
        }
        h += "</table><div class=\"grid\">" + barChart("GPU time per frame", cost, "ms") + barChart("FLIP against the reference", err, "") +
             "</div>";
        h += "<div class=\"grid\">";
        for (const StudyEntry& e : r.entries) {
            if (viewName(e, several) != cam || isAoGroup(e.group)) continue;  // the AO section shows those
            const StudyEntry* ref = byName.count(e.reference) ? byName[e.reference] : nullptr;
            h += "<figure>";
            if (ref) {
                std::string id = fmt::format("ab{}", slider++);
                h += fmt::format(
                    "<div class=\"ab\"><img src=\"{}\"><img class=\"top\" id=\"{}\" src=\"{}\">"
                    "<input type=\"range\" min=\"0\" max=\"100\" value=\"50\" "
                    "oninput=\"document.getElementById('{}').style.clipPath='inset(0 '+(100-this.value)+'% 0 0)'\"></div>",
                    dataUri(ref->image), id, dataUri(e.image), id);
                h += fmt::format(
                    "<div class=\"grid\"><img src=\"{}\" title=\"FLIP error (magma)\"><img src=\"{}\" title=\"|difference|\"></div>",
                    dataUri(e.flipMap), dataUri(e.diffMap));
            } else {
                h += fmt::format("<img src=\"{}\">", dataUri(e.image));
            }
            h += fmt::format(
                "<figcaption><b>{}</b>{}</figcaption></figure>", esc(e.name),
                ref ? fmt::format(" vs {}: FLIP {:.4f}, PSNR {:.2f} dB; below: FLIP map, |difference|", esc(e.reference), e.flip, e.psnr)
                    : "");
        }
        h += "</div>";
    }
    h += aoSection(r);
    h += lensSection(r);
    h += temporalSection(r);
    h += "<h2>Settings</h2><pre>" + esc(r.entries.empty() ? "" : r.entries.front().settings.dump(1)) + "</pre>";
    return h + "</body></html>\n";
}

}  // namespace afterglow::analysis
