#include "asset/texture_lookup.h"

#include <algorithm>
#include <cctype>
#include <vector>

namespace afterglow {

namespace fs = std::filesystem;

std::string percentDecode(const std::string& uri) {
    auto hex = [](char c) { return std::isdigit(uint8_t(c)) ? c - '0' : std::tolower(uint8_t(c)) - 'a' + 10; };
    std::string out;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uint8_t(uri[i + 1])) && std::isxdigit(uint8_t(uri[i + 2]))) {
            out.push_back(char(hex(uri[i + 1]) * 16 + hex(uri[i + 2])));
            i += 2;
        } else {
            out.push_back(uri[i]);
        }
    }
    return out;
}

namespace {

bool isFile(const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

// `name` in `folder`, in any case ("Wood.JPG" for "wood.jpg": files made on Windows).
fs::path inFolder(const fs::path& folder, const std::string& name) {
    if (isFile(folder / name)) return folder / name;
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
        if (lower(it->path().filename().string()) == lower(name) && isFile(it->path())) return it->path();
    return {};
}

}  // namespace

std::string normaliseReference(std::string ref, bool percentEncoded) {
    if (percentEncoded) ref = percentDecode(ref);
    std::replace(ref.begin(), ref.end(), '\\', '/');
    if (ref.rfind("file://", 0) == 0) ref = ref.substr(7);
    return ref;
}

TextureLookup locateTexture(const fs::path& modelDir, const std::string& reference, bool percentEncoded) {
    std::string ref = normaliseReference(reference, percentEncoded);
    TextureLookup out;
    out.name = fs::path(ref).filename().string();
    std::vector<fs::path> asWritten;
    fs::path p(ref);
    asWritten.push_back(p.is_absolute() ? p : modelDir / p);
    // "\..\textures\x.jpg": relative to the model, though the leading slash says otherwise.
    if (ref.rfind("/..", 0) == 0) asWritten.push_back(modelDir / ref.substr(1));
    for (const fs::path& c : asWritten)
        if (fs::path f = inFolder(c.parent_path(), c.filename().string()); !f.empty()) {
            out.file = f;
            out.byName = f != c;  // the name's case differs
            return out;
        }
    if (out.name.empty()) return out;
    // Beside the model, in textures/, and in the folder the path names beside the model's own
    // ("D:/work/models/OBJ/wood.jpg" from models/FBX/x.fbx: models/OBJ/wood.jpg).
    std::vector<fs::path> folders = {modelDir, modelDir / "textures", modelDir / "Textures"};
    fs::path named = fs::path(ref).parent_path().filename();
    if (!named.empty() && named != ".." && named != ".") folders.push_back(modelDir.parent_path() / named);
    for (const fs::path& folder : folders)
        if (fs::path f = inFolder(folder, out.name); !f.empty()) {
            out.file = f;
            out.byName = true;
            return out;
        }
    return out;
}

}  // namespace afterglow
