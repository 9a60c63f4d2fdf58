#include "core/settings.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include "core/file.h"

namespace afterglow {

JsonObject::JsonObject(const Json& j, std::string path, std::string file) : j_(j), path_(std::move(path)), file_(std::move(file)) {
    if (!j_.is_object()) throw JsonError(file_, path_, "expected an object");
}

std::string JsonObject::pathOf(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

const Json* JsonObject::find(const std::string& key) {
    used_.push_back(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
}

void JsonObject::fail(const std::string& key, const std::string& what) const { throw JsonError(file_, pathOf(key), what); }

void JsonObject::finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
        if (std::find(used_.begin(), used_.end(), it.key()) == used_.end()) fail(it.key(), "unknown field");
}

// Judged as the float it will be stored as: the double 0.001 lies below the float 0.001f, and
// a bound written in the code must be accepted when a file writes it.
static bool outsideFloatRange(double d, float lo, float hi) {
    if (!std::isfinite(d) || std::abs(d) > double(std::numeric_limits<float>::max())) return true;
    float f = float(d);
    return f < lo || f > hi;
}

bool JsonObject::read(const std::string& key, float& out, float lo, float hi) {
    const Json* v = find(key);
    if (!v) return false;
    if (!v->is_number()) fail(key, "expected a number");
    double d = v->get<double>();
    if (outsideFloatRange(d, lo, hi)) fail(key, fmt::format("{} is out of range [{}, {}]", d, lo, hi));
    out = toFloatInRange(d, [&](const std::string& why) { fail(key, why); });
    return true;
}

bool JsonObject::read(const std::string& key, int& out, int lo, int hi) {
    const Json* v = find(key);
    if (!v) return false;
    if (!v->is_number_integer()) fail(key, "expected an integer");
    int64_t d = v->get<int64_t>();
    if (d < lo || d > hi) fail(key, fmt::format("{} is out of range [{}, {}]", d, lo, hi));
    out = int(d);
    return true;
}

bool JsonObject::read(const std::string& key, bool& out) {
    const Json* v = find(key);
    if (!v) return false;
    if (!v->is_boolean()) fail(key, "expected true or false");
    out = v->get<bool>();
    return true;
}

bool JsonObject::read(const std::string& key, std::string& out) {
    const Json* v = find(key);
    if (!v) return false;
    if (!v->is_string()) fail(key, "expected a string");
    out = v->get<std::string>();
    return true;
}

std::string resolveAgainst(const std::string& file, const std::string& written) {
    std::filesystem::path p = resolvePath({}, written);  // backslashes read as '/'
    if (written.empty() || p.is_absolute() || file.empty()) return p.string();
    return (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
}

bool JsonObject::read(const std::string& key, FilePath& out) {
    std::string written;
    if (!read(key, written)) return false;
    out.path = resolveAgainst(file_, written);
    return true;
}

bool JsonObject::read(const std::string& key, glm::vec3& out) {
    const Json* v = find(key);
    if (!v) return false;
    if (!v->is_array() || v->size() != 3) fail(key, "expected an array of 3 numbers");
    for (int i = 0; i < 3; ++i) {
        if (!(*v)[i].is_number()) fail(key, "expected an array of 3 numbers");
        out[i] = toFloatInRange((*v)[i].get<double>(), [&](const std::string& why) { fail(key, why); });
    }
    return true;
}

bool JsonObject::readChoice(const std::string& key, int& index, ChoiceNames names) {
    std::string s;
    if (!read(key, s)) return false;
    auto it = std::find(names.begin(), names.end(), s);
    if (it == names.end()) fail(key, fmt::format("'{}' is not one of: {}", s, fmt::join(names, ", ")));
    index = int(it - names.begin());
    return true;
}

bool JsonObject::readChoice(const std::string& key, std::string& out, const std::vector<std::string>& options) {
    std::vector<const char*> names;
    for (const std::string& o : options) names.push_back(o.c_str());
    int i = 0;
    if (!readChoice(key, i, names)) return false;
    out = options[size_t(i)];
    return true;
}

float toFloatInRange(double d, const std::function<void(const std::string&)>& fail) {
    constexpr double kMax = std::numeric_limits<float>::max();
    if (!std::isfinite(d) || std::abs(d) > kMax) fail(fmt::format("{} is out of range (a float holds at most ±{:.6g})", d, kMax));
    return float(d);
}

// An array index, or nullopt if `s` is not a plain decimal number.
static std::optional<size_t> parseIndex(const std::string& s) {
    if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), ::isdigit)) return std::nullopt;
    return size_t(std::stoul(s));
}

// The components of an override's path, with `fallbackRoot` in front when the first is not a
// top-level key ("bloom.intensity" → post, bloom, intensity).
static std::vector<std::string> overrideParts(const std::string& assignment, const std::string& fallbackRoot,
                                              const std::vector<std::string>& topLevelKeys) {
    auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) throw Error("--set", fmt::format("'{}': expected path=value", assignment));
    std::string path = assignment.substr(0, eq);
    std::vector<std::string> parts;
    for (size_t start = 0;;) {
        size_t dot = path.find('.', start);
        parts.push_back(path.substr(start, dot - start));
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    for (auto& p : parts)
        if (p.empty()) throw Error("--set", fmt::format("'{}': empty path component", assignment));
    if (std::find(topLevelKeys.begin(), topLevelKeys.end(), parts[0]) == topLevelKeys.end()) parts.insert(parts.begin(), fallbackRoot);
    return parts;
}

// An override's value: JSON where it parses (numbers, booleans, arrays), else the text itself.
static Json overrideValue(const std::string& assignment, const std::string& value) {
    try {
        return Json::parse(value);
    } catch (const Json::out_of_range&) {
        throw Error("--set", fmt::format("'{}': {} is out of range", assignment, value));
    } catch (const Json::exception&) { return value; }
}

std::string overrideAt(const std::string& jsonPath, const std::vector<std::string>& overrides, const std::string& fallbackRoot,
                       const std::vector<std::string>& topLevelKeys) {
    if (jsonPath.empty()) return {};
    // "models[0].position" → "models.0.position", the override's spelling.
    std::string path;
    for (char c : jsonPath)
        if (c == '[') path += '.';
        else if (c != ']') path += c;
    auto within = [](const std::string& a, const std::string& b) {  // a is b or lies under it
        return a.rfind(b, 0) == 0 && (a.size() == b.size() || a[b.size()] == '.');
    };
    for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {  // the last one wins
        std::vector<std::string> parts;
        try {
            parts = overrideParts(*it, fallbackRoot, topLevelKeys);
        } catch (const Error&) { continue; }
        std::string joined = fmt::format("{}", fmt::join(parts, "."));
        if (within(path, joined) || within(joined, path)) return *it;
    }
    return {};
}

void applyOverride(Json& doc, const std::string& assignment, const std::string& fallbackRoot,
                   const std::vector<std::string>& topLevelKeys) {
    std::vector<std::string> parts = overrideParts(assignment, fallbackRoot, topLevelKeys);
    std::string value = assignment.substr(assignment.find('=') + 1);
    Json parsed = overrideValue(assignment, value);
    Json* node = &doc;
    for (size_t i = 0; i + 1 < parts.size(); ++i) {
        const std::string& p = parts[i];
        if (node->is_array()) {
            std::optional<size_t> idx = parseIndex(p);
            if (!idx) throw Error("--set", fmt::format("'{}': '{}' is not an array index", assignment, p));
            if (*idx >= node->size()) throw Error("--set", fmt::format("'{}': index {} out of range", assignment, *idx));
            node = &(*node)[*idx];
        } else {
            if (node->is_null()) *node = Json::object();
            if (!node->is_object()) throw Error("--set", fmt::format("'{}': '{}' is not an object", assignment, p));
            node = &(*node)[p];
        }
    }
    if (node->is_null()) *node = Json::object();
    if (node->is_array()) {
        std::optional<size_t> idx = parseIndex(parts.back());
        if (!idx) throw Error("--set", fmt::format("'{}': '{}' is not an array index", assignment, parts.back()));
        if (*idx >= node->size()) throw Error("--set", fmt::format("'{}': index {} out of range", assignment, *idx));
        (*node)[*idx] = parsed;
    } else if (node->is_object()) {
        (*node)[parts.back()] = parsed;
    } else {
        throw Error("--set", fmt::format("'{}': parent is not an object", assignment));
    }
}

}  // namespace afterglow
