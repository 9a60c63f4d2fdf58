// The rules every output follows (docs/robustness.md, "Writing outputs"): never replace what is
// not a regular file, never write over an input of the run, write through symlinks, create
// missing folders; and inputs whose names are symlink loops say so.
#include "core/file.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "asset/image.h"
#include "core/error.h"
#include "support/gpu_fixture.h"  // TempDir

using namespace afterglow;
using test::errorOf;
namespace fs = std::filesystem;

namespace {

std::string contents(const fs::path& p) {
    std::ostringstream ss;
    ss << std::ifstream(p, std::ios::binary).rdbuf();
    return ss.str();
}

Image tiny() {
    Image img;
    img.width = img.height = 2;
    img.u8.assign(16, 200);
    return img;
}

}  // namespace

TEST(Outputs, NeverReplaceWhatIsNotARegularFile) {
    test::TempDir dir;
    // A FIFO stands in for a device (/dev/null): a broken rule would only replace the FIFO.
    fs::path fifo = dir.path / "fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    fs::create_symlink(fifo, dir.path / "link-to-fifo.png");
    fs::create_directory(dir.path / "folder.png");
    std::string err = errorOf([&] { writeFileAtomic(fifo, std::string("x")); });
    EXPECT_EQ(err, fifo.string() + ": exists and is not a regular file (a device or pipe): not replacing it");
    EXPECT_NE(errorOf([&] { writePng(dir.path / "link-to-fifo.png", tiny()); }).find("not a regular file"), std::string::npos);
    Image hdr;
    hdr.width = hdr.height = 1;
    hdr.type = Image::Type::F32;
    hdr.f32.assign(4, 1.0f);
    EXPECT_NE(errorOf([&] { writeExr(fifo, hdr); }).find("not a regular file"), std::string::npos);
    EXPECT_NE(errorOf([&] { writePng(dir.path / "folder.png", tiny()); }).find("is a folder"), std::string::npos);
    EXPECT_TRUE(fs::is_fifo(fifo));
    EXPECT_TRUE(fs::is_symlink(dir.path / "link-to-fifo.png"));
    EXPECT_TRUE(fs::is_directory(dir.path / "folder.png"));
}

TEST(Outputs, NeverWriteOverAnInputOfTheRun) {
    test::TempDir dir;
    fs::path scene = dir.path / "scene.json";
    std::ofstream(scene) << "{}";
    writeFileAtomic(scene, std::string("{ }"));  // not read yet: an ordinary output
    fs::create_symlink(scene, dir.path / "alias.json");
    fs::create_hard_link(scene, dir.path / "hard.json");
    (void)readTextFile(scene);
    for (const char* name : {"scene.json", "alias.json", "hard.json"}) {
        fs::path p = dir.path / name;
        EXPECT_EQ(errorOf([&] { writeFileAtomic(p, std::string("png")); }),
                  p.string() + ": is an input of this run: not writing an output over it");
    }
    fs::path viaDots = dir.path / "sub" / ".." / "scene.json";
    fs::create_directory(dir.path / "sub");
    EXPECT_NE(errorOf([&] { writePng(viaDots, tiny()); }).find("is an input of this run"), std::string::npos);
    EXPECT_EQ(contents(scene), "{ }");
}

// A long-lived process (the viewer, a script, the sanitizer set's shards) reads an input, the
// input is deleted, and a new file gets the freed inode number: that file is an output like any
// other. (ext4 and tmpfs hand a freed number out again at once; where no new file reuses it in
// 64 tries the test has nothing to check and says so.)
TEST(Outputs, AFreedInputsInodeNumberDoesNotMakeANewFileAnInput) {
    ino_t number = 0;
    {
        test::TempDir first;
        fs::path input = first.path / "scene.json";
        std::ofstream(input) << "{}";
        (void)readTextFile(input);
        struct stat st;
        ASSERT_EQ(::stat(input.c_str(), &st), 0);
        number = st.st_ino;
    }  // the input and its folder are gone
    // As the next test of a shard would: a new temporary folder and a file in it, until one
    // reuses the number (ext4 gives it back within a few tries here).
    for (int i = 0; i < 64; ++i) {
        test::TempDir next;
        fs::path out = next.path / "scene.json";
        std::ofstream(out) << "old";
        struct stat st;
        if (::stat(out.c_str(), &st) != 0 || st.st_ino != number) continue;
        EXPECT_EQ(errorOf([&] { writeFileAtomic(out, std::string("new")); }), "");
        EXPECT_EQ(contents(out), "new");
        return;
    }
    GTEST_SKIP() << "no new file reused the freed inode number in 64 tries";
}

TEST(Outputs, WriteThroughSymlinksToTheirTarget) {
    test::TempDir dir;
    fs::create_symlink("real.png", dir.path / "link.png");  // relative, dangling until written
    writePng(dir.path / "link.png", tiny());
    EXPECT_TRUE(fs::is_symlink(dir.path / "link.png")) << "the link stays";
    EXPECT_EQ(contents(dir.path / "real.png").substr(1, 3), "PNG") << "its target holds the image";
    fs::create_symlink("loop-b", dir.path / "loop-a");
    fs::create_symlink("loop-a", dir.path / "loop-b");
    EXPECT_EQ(errorOf([&] { writeFileAtomic(dir.path / "loop-a", std::string("x")); }),
              (dir.path / "loop-a").string() + ": symlink loop (more than 40 links): not writing through it");
    EXPECT_EQ(errorOf([&] { (void)readTextFile(dir.path / "loop-a"); }),
              (dir.path / "loop-a").string() + ": symlink loop (too many levels of symbolic links)");
    fs::create_symlink("gone.json", dir.path / "dangling.json");
    EXPECT_EQ(errorOf([&] { (void)readTextFile(dir.path / "dangling.json"); }),
              (dir.path / "dangling.json").string() + ": symlink to a missing file (gone.json)");
}

TEST(Outputs, MissingFoldersAreCreated) {
    test::TempDir dir;
    fs::path out = dir.path / "new" / "deeper" / "a.png";
    writePng(out, tiny());
    EXPECT_TRUE(fs::is_regular_file(out));
    for (auto& e : fs::directory_iterator(out.parent_path()))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "temporary left: " << e.path();
}

TEST(Outputs, ImageFormatFollowsTheExtension) {
    test::TempDir dir;
    writeImage(dir.path / "a.jpg", tiny());
    writeImage(dir.path / "b.JPEG", tiny());
    writeImage(dir.path / "c.png", tiny());
    EXPECT_EQ(contents(dir.path / "a.jpg").substr(0, 3), "\xFF\xD8\xFF") << "JPEG bytes under .jpg";
    EXPECT_EQ(contents(dir.path / "b.JPEG").substr(0, 3), "\xFF\xD8\xFF");
    EXPECT_EQ(contents(dir.path / "c.png").substr(1, 3), "PNG");
    EXPECT_EQ(loadImage(dir.path / "a.jpg").width, 2);
    EXPECT_EQ(errorOf([&] { writeImage(dir.path / "d.bmp", tiny()); }),
              (dir.path / "d.bmp").string() + ": cannot write images as '.bmp': use .png or .jpg");
    EXPECT_FALSE(fs::exists(dir.path / "d.bmp"));
}

TEST(File, UserCacheDirFollowsTheXdgRules) {
    const char* xdg = std::getenv("XDG_CACHE_HOME");
    const char* home = std::getenv("HOME");
    std::string keepXdg = xdg ? xdg : "", keepHome = home ? home : "";
    ::setenv("HOME", "/home/u", 1);
    ::setenv("XDG_CACHE_HOME", "/var/cache/u", 1);
    EXPECT_EQ(userCacheDir("shaders"), fs::path("/var/cache/u/afterglow/shaders"));
    for (const char* ignored : {"", "relative/cache"}) {  // the XDG spec ignores empty and relative values
        ::setenv("XDG_CACHE_HOME", ignored, 1);
        EXPECT_EQ(userCacheDir("ibl"), fs::path("/home/u/.cache/afterglow/ibl")) << "XDG_CACHE_HOME='" << ignored << "'";
    }
    ::unsetenv("XDG_CACHE_HOME");
    EXPECT_EQ(userCacheDir("ibl"), fs::path("/home/u/.cache/afterglow/ibl"));
    ::unsetenv("HOME");
    EXPECT_EQ(userCacheDir("ibl"), fs::path());
    if (xdg) ::setenv("XDG_CACHE_HOME", keepXdg.c_str(), 1);
    if (home) ::setenv("HOME", keepHome.c_str(), 1);
}
