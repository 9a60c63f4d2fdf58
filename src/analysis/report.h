#pragma once
// The study's report: every number in JSON and CSV, and a self-contained HTML page (images
// inline, A/B sliders, metric tables, cost and error bar charts as inline SVG, the AO variants
// beside ray-traced AO) that opens offline.
#include <map>
#include <string>
#include <vector>

#include "asset/image.h"
#include "core/settings.h"

namespace afterglow::analysis {

struct PassCost {
    std::string name;
    double ms;
};

struct StudyEntry {
    std::string scene;      // the scene file (a study may run several)
    std::string camera;     // the scene camera's name ("cam0", …), "+k" for its k-th orbit
    std::string name;       // e.g. "bloom alone", "all but ssr", "tonemap=agx", "msaa4"
    std::string group;      // baseline | alone | all | all_but | variant | aa | reference | ssr_reference |
                            // ssr_vs_ray_traced | ao_reference | ao_vs_ray_traced | ao_final_reference | ao_final
    std::string reference;  // the entry it is measured against ("" for none)
    double psnr = 0, ssim = 0, flip = 0;
    double gpuMs = 0;
    std::vector<PassCost> passes;
    Image image, flipMap, diffMap;  // diff/flip empty when there is no reference
    Json settings;                  // what ran; the AO part adds variant, half_resolution, bias, mae, ao_ms
};

// One anti-aliasing method along the temporal study's camera path (app/temporal_study.h).
struct TemporalRow {
    std::string scene, camera;  // whose path: the scene file, its camera's name
    std::string method;         // "none", "fxaa", "taa=variance_clip", "taa=variance_clip, scale 0.5", "msaa 4x" …
    double error = 0;           // mean |difference| from the per-frame SSAA 4×4 reference (display values, of 255)
    double flip = 0;            // mean FLIP against it
    double flicker = 0;         // mean per-pixel luma change between frames beyond the reference's own (of 255)
    double ghosting = 0;        // mean |difference| over the pixels the reference marks as disoccluded (of 255)
    double gpuMs = 0;           // median per frame
    Json settings;
};

struct StudyReport {
    std::string scene, device, driver, commandLine, date, timing;
    std::string commit;  // the source the executable was built from (a "+dirty" one had changes)
    int width = 0, height = 0;
    double pixelsPerDegree = 67.0;
    std::vector<StudyEntry> entries;
    std::vector<TemporalRow> temporal;             // empty without --temporal-frames
    int temporalFrames = 0, temporalMeasured = 0;  // frames rendered, frames measured (after warm-up)
    std::string temporalPath;                      // how the camera and the scene moved
    // Scenes that failed to load and were skipped (--keep-going): the file and its error.
    std::vector<std::pair<std::string, std::string>> skipped;
};

// Whether the report's entries come from more than one scene; the name of an entry's view in the
// page: its camera, after its scene's file name when there are several.
bool severalScenes(const StudyReport& r);
std::string viewName(const StudyEntry& e, bool severalScenes);

// The cross-scene summary: per family of methods measured against a ground truth, each method's
// mean error and cost over every view, its error per scene, and whether it is on the family's
// Pareto front (no other method is both cheaper and closer).
struct MethodSummary {
    std::string name;
    double error = 0, costMs = 0;           // means over the views that ran it
    std::map<std::string, double> byScene;  // scene (file stem) -> mean error there
    bool pareto = false;
};
struct FamilySummary {
    std::string family, reference, errorName, costName;
    std::vector<MethodSummary> methods;  // in the order they first appear
};
std::vector<FamilySummary> summarize(const StudyReport& r);

Json toJson(const StudyReport& r);
std::string toCsv(const StudyReport& r);
std::string toHtml(const StudyReport& r);
std::string base64(const std::vector<uint8_t>& bytes);

}  // namespace afterglow::analysis
