#pragma once
// Settings as plain structs with defaults; each struct lists its fields once in `visit`, and the
// same list drives JSON reading (strict: unknown keys and wrong types are errors naming the JSON
// path), JSON writing and, later, UI generation.
#include <functional>
#include <glm/glm.hpp>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.h"

namespace afterglow {

using Json = nlohmann::json;

// A setting that names a file (a LUT, a dirt image). Read from a scene file, a relative path is
// taken relative to that file's folder (backslashes read as '/'); empty means none.
struct FilePath {
    std::string path;
    bool empty() const { return path.empty(); }
};
// `written` as a path: relative ones against the folder of `file` (a JSON file, may be empty).
std::string resolveAgainst(const std::string& file, const std::string& written);

// An error at one place of a JSON document: the file, the JSON path ("models[0].position") and
// the reason, so a caller can tell which --set override put the value there.
class JsonError : public Error {
public:
    JsonError(const std::string& file, std::string jsonPath, std::string reason)
        : Error(file, (jsonPath.empty() ? "(root)" : jsonPath) + ": " + reason), path_(std::move(jsonPath)), reason_(std::move(reason)) {}
    const std::string& jsonPath() const { return path_; }
    const std::string& reason() const { return reason_; }

private:
    std::string path_, reason_;
};

// A choice is an `enum class` whose enumerators are 0..n-1, named by an overload
// `ChoiceNames choiceNames(E)` found next to it (ADL): JSON, `--set` and the UI see the names,
// the code sees the enum. `AFTERGLOW_CHOICE(E, "a", "b")` after `enum class E { a, b }` declares it.
using ChoiceNames = std::span<const char* const>;

template <class E>
concept Choice = std::is_enum_v<E> && requires(E e) {
    { choiceNames(e) } -> std::convertible_to<ChoiceNames>;
};

#define AFTERGLOW_CHOICE(E, ...)                                \
    inline constexpr const char* k##E##Names[] = {__VA_ARGS__}; \
    constexpr ChoiceNames choiceNames(E) { return k##E##Names; }

// The name of a choice's value ("pyramid").
template <Choice E>
const char* nameOf(E e) {
    return choiceNames(e)[size_t(e)];
}
// The value named `name`, or false if no value has that name.
template <Choice E>
bool parseChoice(std::string_view name, E& out) {
    ChoiceNames n = choiceNames(E{});
    for (size_t i = 0; i < n.size(); ++i)
        if (name == n[i]) return out = E(i), true;
    return false;
}

// Every visitor takes a choice as (key, index, names); the typed form `v.choice(key, e)` that
// visit lists call goes through here, so each visitor writes one line for it.
template <class V, Choice E>
void choiceByIndex(V& v, const char* k, E& x) {
    int i = int(x);
    v.choice(k, i, choiceNames(x));
    x = E(i);
}

// A strict view of one JSON object: every key must be consumed before finish().
class JsonObject {
public:
    JsonObject(const Json& j, std::string path, std::string file);
    const std::string& path() const { return path_; }
    const std::string& file() const { return file_; }
    std::string pathOf(const std::string& key) const;
    // nullptr if absent; marks the key as known.
    const Json* find(const std::string& key);
    [[noreturn]] void fail(const std::string& key, const std::string& what) const;
    void finish() const;  // throws on the first unknown key

    bool read(const std::string& key, float& out, float lo = -1e30f, float hi = 1e30f);
    bool read(const std::string& key, int& out, int lo = -(1 << 30), int hi = 1 << 30);
    bool read(const std::string& key, bool& out);
    bool read(const std::string& key, std::string& out);
    bool read(const std::string& key, FilePath& out);  // resolved against the file (resolveAgainst)
    bool read(const std::string& key, glm::vec3& out);
    bool readChoice(const std::string& key, int& index, ChoiceNames names);
    bool readChoice(const std::string& key, std::string& out, const std::vector<std::string>& options);

private:
    const Json& j_;
    std::string path_;
    std::string file_;
    std::vector<std::string> used_;
};

// Visitors for Settings structs: `s.visit(v)` calls v.field / v.choice for each member.
// `if (v.when(variant == Variant::x)) v.field(...)` marks a field that only the variant (or mode) "x"
// uses: JSON reads and writes every field whatever `when` says; the viewer's panel shows only
// the ones that apply.
struct JsonReadVisitor {
    JsonObject& obj;
    bool when(bool) { return true; }
    void field(const char* k, float& x, float lo = -1e30f, float hi = 1e30f) { obj.read(k, x, lo, hi); }
    void field(const char* k, int& x, int lo = -(1 << 30), int hi = 1 << 30) { obj.read(k, x, lo, hi); }
    void field(const char* k, bool& x) { obj.read(k, x); }
    void field(const char* k, glm::vec3& x) { obj.read(k, x); }
    void field(const char* k, FilePath& x) { obj.read(k, x); }
    void choice(const char* k, int& x, ChoiceNames names) { obj.readChoice(k, x, names); }
    template <Choice E>
    void choice(const char* k, E& x) {
        choiceByIndex(*this, k, x);
    }
};

struct JsonWriteVisitor {
    Json& out;
    bool when(bool) { return true; }
    void field(const char* k, float& x, float = 0, float = 0) { out[k] = x; }
    void field(const char* k, int& x, int = 0, int = 0) { out[k] = x; }
    void field(const char* k, bool& x) { out[k] = x; }
    void field(const char* k, glm::vec3& x) { out[k] = {x.x, x.y, x.z}; }
    void field(const char* k, FilePath& x) { out[k] = x.path; }
    void choice(const char* k, int& x, ChoiceNames names) { out[k] = names[size_t(x)]; }
    template <Choice E>
    void choice(const char* k, E& x) {
        choiceByIndex(*this, k, x);
    }
};

// The visit list seen through one virtual interface, so settings whose type is known only at run
// time (the effect registry's, post/registry.h) can be read, written and drawn by the same
// visitors. `visitAs(settings, visitor)` wraps any of the visitors above.
struct SettingsVisitor {
    virtual ~SettingsVisitor() = default;
    virtual bool when(bool active) = 0;
    virtual void field(const char* k, float& x, float lo = -1e30f, float hi = 1e30f) = 0;
    virtual void field(const char* k, int& x, int lo = -(1 << 30), int hi = 1 << 30) = 0;
    virtual void field(const char* k, bool& x) = 0;
    virtual void field(const char* k, glm::vec3& x) = 0;
    virtual void field(const char* k, FilePath& x) = 0;
    virtual void choice(const char* k, int& index, ChoiceNames names) = 0;
    template <Choice E>
    void choice(const char* k, E& x) {
        choiceByIndex(*this, k, x);
    }
};

template <class V>
struct SettingsVisitorOf final : SettingsVisitor {
    V& v;
    explicit SettingsVisitorOf(V& visitor) : v(visitor) {}
    bool when(bool active) override { return v.when(active); }
    void field(const char* k, float& x, float lo, float hi) override { v.field(k, x, lo, hi); }
    void field(const char* k, int& x, int lo, int hi) override { v.field(k, x, lo, hi); }
    void field(const char* k, bool& x) override { v.field(k, x); }
    void field(const char* k, glm::vec3& x) override { v.field(k, x); }
    void field(const char* k, FilePath& x) override { v.field(k, x); }
    void choice(const char* k, int& x, ChoiceNames names) override { v.choice(k, x, names); }
};

// Visits a settings struct, or settings behind the virtual interface (they have `visitWith`).
template <class S, class V>
void visitAny(S& s, V& v) {
    if constexpr (requires { s.visitWith(v); }) s.visitWith(v);
    else s.visit(v);
}

// The options and the current value of one choice of a visit list ("variant", "operator").
struct ChoiceFinder {
    const char* key;
    int* index = nullptr;
    ChoiceNames names;
    bool when(bool) { return true; }
    template <class T, class... Rest>
    void field(const char*, T&, Rest...) {}
    void choice(const char* k, int& x, ChoiceNames n) {
        if (std::string(k) == key) index = &x, names = n;
    }
    template <Choice E>
    void choice(const char* k, E& x) {
        choiceByIndex(*this, k, x);
    }
};

// Reads `s` (a settings struct, or settings behind the virtual interface) from object `j`.
template <class S>
void readSettings(const Json& j, const std::string& path, const std::string& file, S& s) {
    JsonObject obj(j, path, file);
    JsonReadVisitor v{obj};
    visitAny(s, v);
    obj.finish();
}

template <class S>
Json writeSettings(const S& s) {
    Json j = Json::object();
    JsonWriteVisitor v{j};
    visitAny(const_cast<S&>(s), v);  // visit lists take fields by reference; writing only reads them
    return j;
}

// Applies "a.b.c=value" to a JSON document. The value is parsed as JSON when it can be (numbers,
// booleans, arrays), else taken as a string. A first component that is not a top-level key
// of `doc` is looked up under `fallbackRoot` (so "bloom.intensity" means "post.bloom.intensity").
void applyOverride(Json& doc, const std::string& assignment, const std::string& fallbackRoot, const std::vector<std::string>& topLevelKeys);
// The assignment among `overrides` that wrote the value at `jsonPath` or above or below it
// (same rules as applyOverride), or "" when the value came from the document itself.
std::string overrideAt(const std::string& jsonPath, const std::vector<std::string>& overrides, const std::string& fallbackRoot,
                       const std::vector<std::string>& topLevelKeys);
// Reads a number, guarding what float cannot hold: a finite double beyond float's range (1e39)
// is "out of range", naming the limit, not silently infinite.
float toFloatInRange(double d, const std::function<void(const std::string&)>& fail);

}  // namespace afterglow
