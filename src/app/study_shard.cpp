#include "app/study_shard.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>

#include "asset/image.h"
#include "core/error.h"
#include "core/file.h"

namespace afterglow::study {

namespace fs = std::filesystem;

Shard parseShard(const std::string& text) {
    Shard s;
    size_t slash = text.find('/');
    auto number = [&](const std::string& part, int& out) {
        if (part.empty() || part.size() > 6 || part.find_first_not_of("0123456789") != std::string::npos) return false;
        out = std::stoi(part);
        return true;
    };
    if (slash == std::string::npos || !number(text.substr(0, slash), s.index) || !number(text.substr(slash + 1), s.count))
        throw Error("--shard", fmt::format("'{}': expected i/N, the i-th (from 0) of N shards", text));
    if (s.count < 1) throw Error("--shard", fmt::format("'{}': N must be at least 1", text));
    if (s.index >= s.count) throw Error("--shard", fmt::format("'{}': i must be 0..{}", text, s.count - 1));
    return s;
}

std::string sceneHash(const std::string& file) { return fmt::format("{:016x}", hash64(readTextFile(file))); }

namespace {

const char* kFormat = "afterglow-study-shard/1";

// JSON has no infinity (PSNR of identical images) or NaN: those go as strings.
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf"); }
double number(const Json& j) {
    if (j.is_number()) return j.get<double>();
    const std::string s = j.get<std::string>();
    return s == "inf" ? INFINITY : s == "-inf" ? -INFINITY : NAN;
}

// An entry's numbers and settings as JSON, its images as PNG files in `dir` named from `stem`.
Json entryJson(const analysis::StudyEntry& e, const fs::path& dir, const std::string& stem) {
    Json passes = Json::array();
    for (const analysis::PassCost& p : e.passes) passes.push_back({{"name", p.name}, {"ms", number(p.ms)}});
    Json images = Json::object();
    for (auto [key, img] : {std::pair{"image", &e.image}, {"flip_map", &e.flipMap}, {"diff_map", &e.diffMap}}) {
        if (img->empty()) continue;
        std::string file = fmt::format("{}-{}.png", stem, key);
        std::vector<uint8_t> png = encodePng(*img);
        std::ofstream(dir / file, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
        images[key] = file;
    }
    return {{"scene", e.scene},          {"camera", e.camera},     {"name", e.name},         {"group", e.group},
            {"reference", e.reference},  {"psnr", number(e.psnr)}, {"ssim", number(e.ssim)}, {"flip", number(e.flip)},
            {"gpu_ms", number(e.gpuMs)}, {"passes", passes},       {"settings", e.settings}, {"images", images}};
}

// `dir` empty: without the images.
analysis::StudyEntry entryOf(const Json& j, const fs::path& dir) {
    analysis::StudyEntry e;
    e.scene = j.at("scene");
    e.camera = j.at("camera");
    e.name = j.at("name");
    e.group = j.at("group");
    e.reference = j.at("reference");
    e.psnr = number(j.at("psnr"));
    e.ssim = number(j.at("ssim"));
    e.flip = number(j.at("flip"));
    e.gpuMs = number(j.at("gpu_ms"));
    for (const Json& p : j.at("passes")) e.passes.push_back({p.at("name"), number(p.at("ms"))});
    e.settings = j.at("settings");
    const Json& images = j.at("images");
    for (auto [key, img] : {std::pair{"image", &e.image}, {"flip_map", &e.flipMap}, {"diff_map", &e.diffMap}})
        if (images.contains(key) && !dir.empty()) *img = loadImage(dir / images[key].get<std::string>());
    return e;
}

Json temporalJson(const analysis::TemporalRow& t) {
    return {{"scene", t.scene},
            {"camera", t.camera},
            {"method", t.method},
            {"error", number(t.error)},
            {"flip", number(t.flip)},
            {"flicker", number(t.flicker)},
            {"ghosting", number(t.ghosting)},
            {"gpu_ms", number(t.gpuMs)},
            {"settings", t.settings}};
}

analysis::TemporalRow temporalOf(const Json& j) {
    analysis::TemporalRow t;
    t.scene = j.at("scene");
    t.camera = j.at("camera");
    t.method = j.at("method");
    t.error = number(j.at("error"));
    t.flip = number(j.at("flip"));
    t.flicker = number(j.at("flicker"));
    t.ghosting = number(j.at("ghosting"));
    t.gpuMs = number(j.at("gpu_ms"));
    t.settings = j.at("settings");
    return t;
}

Json itemJson(const ItemResult& item, size_t k, const fs::path& dir) {
    Json entries = Json::array(), temporal = Json::array();
    for (size_t i = 0; i < item.entries.size(); ++i) entries.push_back(entryJson(item.entries[i], dir, fmt::format("{}-{}", k, i)));
    for (const analysis::TemporalRow& t : item.temporal) temporal.push_back(temporalJson(t));
    return {{"id", item.id},
            {"entries", entries},
            {"temporal", temporal},
            {"temporal_frames", item.temporalFrames},
            {"temporal_measured", item.temporalMeasured},
            {"temporal_path", item.temporalPath}};
}

ItemResult itemOf(const Json& j, const fs::path& dir) {
    ItemResult item;
    item.id = j.at("id");
    for (const Json& e : j.at("entries")) item.entries.push_back(entryOf(e, dir));
    for (const Json& t : j.at("temporal")) item.temporal.push_back(temporalOf(t));
    item.temporalFrames = j.at("temporal_frames");
    item.temporalMeasured = j.at("temporal_measured");
    item.temporalPath = j.at("temporal_path");
    return item;
}

}  // namespace

void writePartial(const Partial& p) {
    const fs::path dir = fs::absolute(p.dir).lexically_normal();
    fs::create_directories(dir.parent_path());
    const fs::path tmp = dir.parent_path() / fmt::format(".{}.tmp-{}", dir.filename().string(), getpid());
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    Json items = Json::array();
    for (size_t k = 0; k < p.items.size(); ++k) items.push_back(itemJson(p.items[k], k, tmp));
    Json doc = p.header;
    doc["format"] = kFormat;
    doc["shard"] = {{"index", p.shard.index}, {"count", p.shard.count}};
    doc["items"] = items;
    std::ofstream(tmp / "shard.json") << doc.dump(1) << "\n";
    // A shard that ran before (a resubmitted task) is replaced whole.
    fs::remove_all(dir);
    fs::rename(tmp, dir);
}

Partial readPartial(const fs::path& dir, bool images) {
    const fs::path file = dir / "shard.json";
    if (!fs::is_directory(dir)) throw Error(dir.string(), "no such shard folder");
    if (!fs::exists(file)) throw Error(dir.string(), "not a study shard (no shard.json)");
    Partial p;
    p.dir = dir;
    try {
        p.header = Json::parse(readTextFile(file));
        if (p.header.value("format", "") != kFormat) throw Error(file.string(), fmt::format("not a {} file", kFormat));
        p.shard = {p.header.at("shard").at("index"), p.header.at("shard").at("count")};
        for (const Json& item : p.header.at("items")) p.items.push_back(itemOf(item, images ? dir : fs::path()));
    } catch (const Json::exception& e) { throw Error(file.string(), fmt::format("malformed shard: {}", e.what())); }
    p.header.erase("items");
    p.header.erase("shard");
    return p;
}

analysis::StudyReport assemble(const Json& header, const std::vector<const ItemResult*>& itemsInOrder) {
    analysis::StudyReport r;
    r.scene = header.at("scene_list");
    r.commit = header.at("commit");
    r.device = header.at("device");
    r.driver = header.at("driver");
    r.commandLine = header.at("command");
    r.date = header.at("date");
    r.timing = header.at("timing");
    r.width = header.at("width");
    r.height = header.at("height");
    r.pixelsPerDegree = header.at("flip_pixels_per_degree");
    for (const Json& s : header.at("skipped")) r.skipped.push_back({s.at("file"), s.at("error")});
    for (const ItemResult* item : itemsInOrder) {
        r.entries.insert(r.entries.end(), item->entries.begin(), item->entries.end());
        r.temporal.insert(r.temporal.end(), item->temporal.begin(), item->temporal.end());
        if (!item->temporal.empty()) {
            r.temporalFrames = item->temporalFrames;
            r.temporalMeasured = item->temporalMeasured;
            r.temporalPath = item->temporalPath;
        }
    }
    return r;
}

namespace {

// Why `b` is not a shard of the same study as `a`, or "" when it is.
std::string mismatch(const Partial& a, const Partial& b) {
    if (a.header["commit"] != b.header["commit"])
        return fmt::format("built from commit {}, {} from {}", b.header["commit"].get<std::string>(), a.dir.string(),
                           a.header["commit"].get<std::string>());
    if (a.shard.count != b.shard.count) return fmt::format("one of {} shards, {} one of {}", b.shard.count, a.dir.string(), a.shard.count);
    const Json &sa = a.header["scenes"], &sb = b.header["scenes"];
    for (size_t i = 0; i < std::min(sa.size(), sb.size()); ++i)
        if (sa[i] != sb[i])
            return fmt::format("read another scene file than {} did: {} (hash {} vs {})", a.dir.string(), sb[i]["file"].get<std::string>(),
                               sb[i]["hash"].get<std::string>(), sa[i]["hash"].get<std::string>());
    if (sa.size() != sb.size()) return fmt::format("studies {} scene(s), {} {}", sb.size(), a.dir.string(), sa.size());
    for (const char* key : {"settings", "skipped", "device", "work"})
        if (a.header[key] != b.header[key]) return fmt::format("its {} differ from {}'s", key, a.dir.string());
    return "";
}

}  // namespace

analysis::StudyReport merge(const std::vector<Partial>& shards) {
    if (shards.empty()) throw Error("study merge", "no shard folders given");
    const Partial& first = shards.front();
    std::map<int, const Partial*> byIndex;
    for (const Partial& p : shards) {
        if (std::string why = mismatch(first, p); !why.empty()) throw Error(p.dir.string(), "a shard of another study: " + why);
        if (auto [it, fresh] = byIndex.emplace(p.shard.index, &p); !fresh)
            throw Error(p.dir.string(),
                        fmt::format("shard {}/{} is given twice (also {})", p.shard.index, p.shard.count, it->second->dir.string()));
    }
    std::vector<std::string> missing;
    for (int i = 0; i < first.shard.count; ++i)
        if (!byIndex.count(i)) missing.push_back(fmt::format("{}/{}", i, first.shard.count));
    if (!missing.empty())
        throw Error("study merge", fmt::format("missing shard(s) {}: rerun them with --shard and merge again", fmt::join(missing, ", ")));
    std::map<std::string, const ItemResult*> byId;
    for (const Partial& p : shards)
        for (const ItemResult& item : p.items) byId[item.id] = &item;
    std::vector<const ItemResult*> ordered;
    const Json& work = first.header["work"];
    for (size_t k = 0; k < work.size(); ++k) {
        const Partial& owner = *byIndex.at(int(k % size_t(first.shard.count)));
        auto it = byId.find(work[k].get<std::string>());
        if (it == byId.end()) throw Error(owner.dir.string(), fmt::format("lacks its work item '{}'", work[k].get<std::string>()));
        ordered.push_back(it->second);
    }
    Json header = first.header;
    header["command"] = fmt::format("{} (merged from {} shards)", header["command"].get<std::string>(), first.shard.count);
    return assemble(header, ordered);
}

}  // namespace afterglow::study
