#pragma once
// `afterglow study`: what each post-process changes (PSNR / SSIM / FLIP against the baseline or
// a ground-truth reference) and what it costs (GPU ms), as an HTML report plus JSON and CSV.
#include <string>
#include <vector>

#include "gpu/context.h"

namespace afterglow::study {

struct Options {
    std::vector<std::string> scenes;  // scene files (or built-in names), studied in this order
    std::string camera;               // --camera: only this camera of each scene (name or index); empty = every camera
    std::string output = "study";
    int width = 320, height = 180;
    int cameras = 1;
    int temporalFrames = 16;  // the temporal part's path length (0: skip it)
    float temporalDegreesPerFrame = 1.0f;
    int lensSamples = 128;  // renders per accumulation reference of the camera part (0: skip it)
    // The parts to run (effects, reflections, ao, lens, temporal); empty: all of them.
    std::vector<std::string> parts;
    double pixelsPerDegree = 67.0;
    std::vector<std::string> overrides;
    std::string commandLine;
    gpu::ContextOptions gpu;
    std::string shard;       // "i/N": run only the i-th of N slices of the work list, write a partial result (app/study_shard.h)
    bool keepGoing = false;  // skip a scene that fails to load (the report names it) instead of stopping
    bool html = true;        // false: results.json and results.csv only (a page of every image is too big at 1080p)
};

int run(const Options& o);
// `study merge`: the shards' partial results (folders written by --shard) into one report.
// `html` false: results.json and results.csv only, without reading the shards' images.
int runMerge(const std::vector<std::string>& shardDirs, const std::string& output, bool html = true);

}  // namespace afterglow::study
