#pragma once
// The study's work list split into shards (`study --shard i/N`), each a self-describing partial
// result on disk, and `study merge`, which checks the shards belong together and assembles the
// report an unsharded run writes.
//
// Work items are (scene, camera view, part): the parts measured per view (effects, reflections,
// ao) and per scene camera (lens, temporal). A part is the unit because its entries are measured
// against references rendered within it ("bloom alone" against "baseline", every AO variant
// against its ray-traced visibility); splitting one would render those references twice.
// Shard i takes the items at positions i, i+N, i+2N … of the list, which depends only on the
// scenes and the settings, so every shard computes the same list.
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/report.h"
#include "core/settings.h"

namespace afterglow::study {

struct Shard {
    int index = 0, count = 1;
    bool takes(size_t position) const { return position % size_t(count) == size_t(index); }
};
// "i/N" with 0 <= i < N; anything else is an error naming --shard and the text.
Shard parseShard(const std::string& text);

// What one work item measured: its entries and, for a temporal item, its rows.
struct ItemResult {
    std::string id;
    std::vector<analysis::StudyEntry> entries;
    std::vector<analysis::TemporalRow> temporal;
    int temporalFrames = 0, temporalMeasured = 0;
    std::string temporalPath;
};

// What every shard of one study shares (checked by merge) and what tells them apart.
// `header` holds: commit, settings, scenes (file + hash), skipped scenes, work (every item's id,
// in order), device, driver, timing, command, date, width, height, flip_pixels_per_degree.
struct Partial {
    std::filesystem::path dir;
    Json header;
    Shard shard;
    std::vector<ItemResult> items;
};

// Writes `p` into p.dir atomically: everything goes into a temporary folder beside it, renamed
// into place last, so a killed task leaves no shard (only a temporary that merge ignores).
void writePartial(const Partial& p);
// `images` false: the entries without their images (for a report without its page).
Partial readPartial(const std::filesystem::path& dir, bool images = true);

// The report of an unsharded run: the header's fields, then the items in the order of its work
// list. Used by the unsharded run and by merge alike, so both write the same report.
analysis::StudyReport assemble(const Json& header, const std::vector<const ItemResult*>& itemsInOrder);

// The shards' report, after checking that they are one study (same commit, settings, scene
// files, device and work list) and that each of 0..N-1 is there once.
analysis::StudyReport merge(const std::vector<Partial>& shards);

// The fingerprint of a scene file (64-bit FNV-1a of its bytes, as hex): shards of a study must
// have read the same files.
std::string sceneHash(const std::string& file);

}  // namespace afterglow::study
