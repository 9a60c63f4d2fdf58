#include "asset/cube_lut.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/error.h"
#include "core/file.h"

namespace afterglow {

namespace {

// The words of one line, split at spaces and tabs (the spec's separators). Only the first five
// are kept: the longest line (DOMAIN_MIN r g b) has four, and an error about a word too many
// shows the fifth; the count says how many there were.
struct Words {
    std::array<std::string_view, 5> at;
    size_t count = 0;
};

Words splitWords(std::string_view line) {
    Words w;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i == start) break;
        if (w.count < w.at.size()) w.at[w.count] = line.substr(start, i - start);
        ++w.count;
    }
    return w;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
}

// A word as an error message shows it: quoted, printable ASCII, at most 32 characters.
std::string quoted(std::string_view s) {
    std::string out = "'";
    for (char ch : s.substr(0, 32)) {
        auto u = static_cast<unsigned char>(ch);
        out += u >= 0x20 && u < 0x7f ? std::string(1, ch) : fmt::format("\\x{:02x}", u);
    }
    return out + (s.size() > 32 ? "...'" : "'");
}

// A keyword starts with a letter; "nan", "inf" and "infinity" also do, but they are (bad) numbers
// of a table row, so that the row's error says what is wrong with them.
bool isKeyword(std::string_view w) {
    char c = w[0];
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_')) return false;
    double d;
    return std::from_chars(w.data(), w.data() + w.size(), d).ptr != w.data() + w.size();
}

enum Keyword : unsigned { kTitle = 1, kSize = 2, kDomainMin = 4, kDomainMax = 8, kInputRange = 16 };

unsigned keywordBit(std::string_view key) {
    if (key == "TITLE") return kTitle;
    if (key == "LUT_3D_SIZE") return kSize;
    if (key == "DOMAIN_MIN") return kDomainMin;
    if (key == "DOMAIN_MAX") return kDomainMax;
    if (key == "LUT_3D_INPUT_RANGE") return kInputRange;  // Resolve's: one range for all channels
    return 0;
}

class LutParser {
public:
    LutParser(const std::string& name, size_t textBytes) : name_(name), textBytes_(textBytes) {}
    CubeLut run(std::string_view text);

private:
    void parseLine(std::string_view text);
    void keyword(const Words& w, std::string_view text);
    void title(std::string_view rest);
    void sizeKeyword(const Words& w);
    void row(const Words& w);
    void expectCount(const Words& w, size_t first, size_t count, std::string_view what) const;
    glm::vec3 triple(const Words& w, size_t first, std::string_view what) const;
    float number(std::string_view w) const;
    void checkDomain() const;
    void finish() const;
    size_t entries() const { return size_t(lut_.size) * lut_.size * lut_.size; }
    [[noreturn]] void fail(const std::string& problem, size_t line = 0) const {
        throw Error(name_, fmt::format("line {}: {}", line ? line : line_, problem));
    }

    const std::string& name_;
    size_t textBytes_;
    CubeLut lut_;
    size_t line_ = 0;
    unsigned seen_ = 0;      // Keyword bits
    size_t domainLine_ = 0;  // the last line that set the domain
};

CubeLut LutParser::run(std::string_view text) {
    if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // UTF-8 byte order mark
    while (!text.empty()) {
        size_t end = text.find('\n');
        std::string_view l = text.substr(0, end);
        text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
        ++line_;
        if (l.ends_with('\r')) l.remove_suffix(1);  // CRLF
        parseLine(l);
    }
    finish();
    return std::move(lut_);
}

void LutParser::parseLine(std::string_view text) {
    Words w = splitWords(text);
    if (w.count == 0 || w.at[0][0] == '#') return;  // blank or a comment
    if (isKeyword(w.at[0])) keyword(w, text);
    else row(w);
}

void LutParser::keyword(const Words& w, std::string_view text) {
    std::string_view key = w.at[0];
    if (key == "LUT_1D_SIZE" || key == "LUT_1D_INPUT_RANGE") fail(fmt::format("1D LUTs are not supported ({})", key));
    unsigned bit = keywordBit(key);
    if (!bit) fail(fmt::format("unknown keyword {}", quoted(key)));
    if (!lut_.table.empty()) fail(fmt::format("{} after the table data (keywords come before it)", key));
    if (seen_ & bit) fail(fmt::format("{} appears twice", key));
    if ((bit == kInputRange && (seen_ & (kDomainMin | kDomainMax))) || ((bit & (kDomainMin | kDomainMax)) && (seen_ & kInputRange)))
        fail("LUT_3D_INPUT_RANGE and DOMAIN_MIN/DOMAIN_MAX both set the domain");
    seen_ |= bit;
    if (bit & (kDomainMin | kDomainMax | kInputRange)) domainLine_ = line_;
    if (bit == kTitle) title(trim(text.substr(size_t(key.data() + key.size() - text.data()))));
    if (bit == kSize) sizeKeyword(w);
    if (bit == kDomainMin) lut_.domainMin = triple(w, 1, key);
    if (bit == kDomainMax) lut_.domainMax = triple(w, 1, key);
    if (bit == kInputRange) {
        expectCount(w, 1, 2, key);
        lut_.domainMin = glm::vec3(number(w.at[1]));
        lut_.domainMax = glm::vec3(number(w.at[2]));
    }
}

// The spec quotes the title; some writers do not (TITLE Warm look), and the title changes no
// colour, so an unquoted one is taken as the rest of the line. Half-quoted ones are refused.
void LutParser::title(std::string_view rest) {
    if (rest.find('"') == std::string_view::npos) {
        lut_.title = std::string(rest);
        return;
    }
    if (rest.size() < 2 || rest.front() != '"' || rest.back() != '"') fail("TITLE needs a string in double quotes: TITLE \"...\"");
    std::string_view inner = rest.substr(1, rest.size() - 2);
    if (inner.find('"') != std::string_view::npos) fail("TITLE has a '\"' inside its quotes");
    lut_.title = std::string(inner);
}

void LutParser::sizeKeyword(const Words& w) {
    expectCount(w, 1, 1, "LUT_3D_SIZE");
    std::string_view s = w.at[1];
    uint64_t n = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
    if (ec == std::errc::invalid_argument || end != s.data() + s.size())
        fail(fmt::format("LUT_3D_SIZE needs a whole number, not {}", quoted(s)));
    if (ec != std::errc() || n < 2 || n > kCubeLutMaxSize)
        fail(fmt::format("LUT_3D_SIZE {} is outside 2 to {}", quoted(s), kCubeLutMaxSize));
    lut_.size = uint32_t(n);
}

void LutParser::row(const Words& w) {
    if (lut_.size == 0) fail("table data before LUT_3D_SIZE");
    if (lut_.table.empty()) {
        checkDomain();  // the keywords are complete
        // A row takes at least 6 bytes ("0 0 0\n"): a short file cannot reserve 256^3 entries.
        lut_.table.reserve(std::min(entries(), textBytes_ / 6 + 1));
    }
    if (lut_.table.size() == entries()) fail(fmt::format("more than the {} entries LUT_3D_SIZE {} needs", entries(), lut_.size));
    lut_.table.push_back(triple(w, 0, "a table row"));
}

void LutParser::expectCount(const Words& w, size_t first, size_t count, std::string_view what) const {
    size_t n = w.count - first;
    if (n < count) fail(fmt::format("{} needs {} number{}, found {}", what, count, count == 1 ? "" : "s", n));
    if (n > count)
        fail(fmt::format("{} needs {} number{}; found more: {}", what, count, count == 1 ? "" : "s", quoted(w.at[first + count])));
}

glm::vec3 LutParser::triple(const Words& w, size_t first, std::string_view what) const {
    expectCount(w, first, 3, what);
    return {number(w.at[first]), number(w.at[first + 1]), number(w.at[first + 2])};
}

float LutParser::number(std::string_view w) const {
    double d = 0;
    auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), d);
    if (ec == std::errc::invalid_argument || end != w.data() + w.size()) fail(fmt::format("{} is not a number", quoted(w)));
    // from_chars calls an underflow (1e-400) out of range too; strtod reads it as (nearly) 0.
    if (ec == std::errc::result_out_of_range) d = std::strtod(std::string(w).c_str(), nullptr);
    if (std::isnan(d) || (ec == std::errc() && std::isinf(d))) fail(fmt::format("{} is not a finite number", quoted(w)));
    if (!(std::fabs(d) <= std::numeric_limits<float>::max())) fail(fmt::format("{} is out of a float's range", quoted(w)));
    return float(d);
}

void LutParser::checkDomain() const {
    for (int k = 0; k < 3; ++k)
        if (!(lut_.domainMin[k] < lut_.domainMax[k]))
            fail(fmt::format("the domain's minimum must be below its maximum ({}: {} is not below {})",
                             std::array{"red", "green", "blue"}[k], lut_.domainMin[k], lut_.domainMax[k]),
                 domainLine_);
}

void LutParser::finish() const {
    if (lut_.size == 0) throw Error(name_, "no LUT_3D_SIZE: not a 3D LUT");
    if (lut_.table.empty()) checkDomain();
    if (lut_.table.size() != entries())
        throw Error(name_, fmt::format("LUT_3D_SIZE {} needs {} entries, found {}", lut_.size, entries(), lut_.table.size()));
}

// The lattice cell a colour falls in: its first entry and the fractions across it per channel.
struct Cell {
    size_t base = 0;
    std::array<size_t, 3> step{};  // from an entry to the next along red, green, blue
    glm::vec3 f{0.0f};
};

Cell locate(const CubeLut& lut, glm::vec3 c) {
    Cell cell;
    size_t n = lut.size, stride = 1;
    for (int k = 0; k < 3; ++k, stride *= n) {
        float t = (c[k] - lut.domainMin[k]) / (lut.domainMax[k] - lut.domainMin[k]) * float(n - 1);
        t = t > 0.0f ? std::min(t, float(n - 1)) : 0.0f;  // clamped; NaN goes to 0
        size_t i = std::min(size_t(t), n - 2);            // the last point is the far side of the last cell
        cell.base += i * stride;
        cell.step[k] = stride;
        cell.f[k] = t - float(i);
    }
    return cell;
}

// The cell's corner `bits` (bit 0 red, 1 green, 2 blue set: the far side on that axis).
glm::vec3 corner(const CubeLut& lut, const Cell& cell, unsigned bits) {
    size_t i = cell.base;
    for (int k = 0; k < 3; ++k)
        if (bits & (1u << k)) i += cell.step[k];
    return lut.table[i];
}

glm::vec3 sampleTrilinear(const CubeLut& lut, const Cell& cell) {
    std::array<glm::vec3, 4> alongRed;
    for (unsigned gb = 0; gb < 4; ++gb) alongRed[gb] = glm::mix(corner(lut, cell, gb << 1), corner(lut, cell, (gb << 1) | 1u), cell.f.r);
    glm::vec3 nearBlue = glm::mix(alongRed[0], alongRed[1], cell.f.g);
    glm::vec3 farBlue = glm::mix(alongRed[2], alongRed[3], cell.f.g);
    return glm::mix(nearBlue, farBlue, cell.f.b);
}

// The 6 tetrahedra that share the cell's black-white diagonal: the one holding the point is
// reached from corner 0 by stepping along the axes in order of decreasing fraction, and the
// point's barycentric weights there are differences of those fractions.
glm::vec3 sampleTetrahedral(const CubeLut& lut, const Cell& cell) {
    std::array<int, 3> a{0, 1, 2};
    std::sort(a.begin(), a.end(), [&](int x, int y) { return cell.f[x] > cell.f[y]; });
    float f0 = cell.f[a[0]], f1 = cell.f[a[1]], f2 = cell.f[a[2]];
    unsigned first = 1u << a[0], second = first | (1u << a[1]);
    return (1.0f - f0) * corner(lut, cell, 0) + (f0 - f1) * corner(lut, cell, first) + (f1 - f2) * corner(lut, cell, second) +
           f2 * corner(lut, cell, 7);
}

}  // namespace

CubeLut parseCubeLut(std::string_view text, const std::string& name) { return LutParser(name, text.size()).run(text); }

CubeLut loadCubeLut(const std::filesystem::path& path) { return parseCubeLut(readTextFile(path), path.string()); }

CubeLut identityCubeLut(uint32_t size) {
    if (size < 2 || size > kCubeLutMaxSize)
        throw Error("", fmt::format("a cube LUT has 2 to {} points a side, not {}", kCubeLutMaxSize, size));
    CubeLut lut;
    lut.size = size;
    lut.table.reserve(size_t(size) * size * size);
    for (uint32_t b = 0; b < size; ++b)
        for (uint32_t g = 0; g < size; ++g)
            for (uint32_t r = 0; r < size; ++r) lut.table.push_back(glm::vec3(float(r), float(g), float(b)) / float(size - 1));
    return lut;
}

glm::vec3 sampleCubeLut(const CubeLut& lut, glm::vec3 c, bool tetrahedral) {
    if (lut.size < 2 || lut.table.size() != size_t(lut.size) * lut.size * lut.size) return c;
    Cell cell = locate(lut, c);
    return tetrahedral ? sampleTetrahedral(lut, cell) : sampleTrilinear(lut, cell);
}

}  // namespace afterglow
