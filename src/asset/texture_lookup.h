#pragma once
// Where a model's texture reference points. Real exporters write paths that are wrong on the
// machine that reads them: Windows absolute paths ("D:/projects/x/wood.jpg"), a leading "\..\",
// "file://" URLs, backslashes; glTF URIs are percent-encoded (glTF 2.0 spec, "URIs": RFC 3986,
// so spaces and non-ASCII names arrive as %20, %C3%A9). A reference that is not found where it
// says is looked for by its file name (ignoring case) next to the model, in a textures/ folder
// beside it and in the folder the path names beside the model's folder, as common viewers
// (Blender's "find missing files", assimp's viewer) do.
#include <filesystem>
#include <string>

namespace afterglow {

// "%20" → " ", "%C3%A9" → "é" (bytes); a '%' without two hex digits stays as written.
std::string percentDecode(const std::string& uri);

// The reference as a path, the way its writer meant it: percent-decoded (glTF), forward slashes,
// no "file://".
std::string normaliseReference(std::string reference, bool percentEncoded);

struct TextureLookup {
    std::filesystem::path file;  // empty: not found
    bool byName = false;         // found by its file name, not where the reference says
    std::string name;            // the file name that was looked for
};

// `percentEncoded`: the reference is a glTF URI. Looks only at regular files.
TextureLookup locateTexture(const std::filesystem::path& modelDir, const std::string& reference, bool percentEncoded);

}  // namespace afterglow
