#pragma once
// The study's report: every number in JSON and CSV, and a self-contained HTML page (images
// inline, A/B sliders, metric tables, cost and error bar charts as inline SVG) that opens offline.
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
    std::string camera;     // "cam0", ...
    std::string name;       // e.g. "bloom alone", "all but ssr", "tonemap=agx", "msaa4"
    std::string group;      // baseline | alone | all | all_but | variant | aa | reference
    std::string reference;  // the entry it is measured against ("" for none)
    double psnr = 0, ssim = 0, flip = 0;
    double gpuMs = 0;
    std::vector<PassCost> passes;
    Image image, flipMap, diffMap;  // diff/flip empty when there is no reference
    Json settings;
};

struct StudyReport {
    std::string scene, device, driver, commandLine, date, timing;
    int width = 0, height = 0;
    double pixelsPerDegree = 67.0;
    std::vector<StudyEntry> entries;
};

Json toJson(const StudyReport& r);
std::string toCsv(const StudyReport& r);
std::string toHtml(const StudyReport& r);
std::string base64(const std::vector<uint8_t>& bytes);

}  // namespace afterglow::analysis
