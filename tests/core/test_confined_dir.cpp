// test_confined_dir.cpp — core/common/confined_dir.h against the plants an attacker with write
// access to a folder would try (links at targets, at subfolders and inside trees, FIFOs, huge
// files, names that climb out), and sha256.h against FIPS 180-4's vectors and every padding
// boundary.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/confined_dir.h"
#include "core/common/sha256.h"

namespace graspd {
namespace {

namespace fs = std::filesystem;
using Kind = ConfinedFileError::Kind;

std::string text_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

class ConfinedDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string base = (fs::temp_directory_path() /
                              ("graspd-confined-" + std::to_string(getpid()) + "-" +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name()))
                                 .string();
    fs::remove_all(base);
    root = base + "/root";
    outside = base + "/outside";
    fs::create_directories(root);
    fs::create_directories(outside);
    std::ofstream(outside / "victim.txt") << "precious";
  }
  void TearDown() override { fs::remove_all(root.parent_path()); }

  // The kind of ConfinedFileError that `action` throws (Kind::other with "none" if it does not).
  template <class F>
  static std::pair<Kind, std::string> refusal(F&& action) {
    try {
      action();
    } catch (const ConfinedFileError& e) {
      return {e.kind(), e.what()};
    }
    return {Kind::other, "none"};
  }

  fs::path root, outside;
};

TEST_F(ConfinedDirTest, WritesReadsAndRefusesToReplaceWhenAsked) {
  const ConfinedDir dir = ConfinedDir::open_root(root, "root");
  dir.write_file("a.txt", std::string_view("one"));
  EXPECT_EQ(dir.read_file("a.txt", 100), "one");
  dir.write_file("a.txt", std::string_view("two"));  // replaced by default
  EXPECT_EQ(dir.read_file("a.txt", 100), "two");
  EXPECT_EQ(refusal([&] { dir.write_file("a.txt", std::string_view("x"), false); }).first,
            Kind::exists);
  EXPECT_EQ(dir.read_file("a.txt", 100), "two");
  EXPECT_EQ(refusal([&] { (void)dir.read_file("a.txt", 2); }).first, Kind::forbidden);
  EXPECT_EQ(refusal([&] { (void)dir.read_file("none.txt", 2); }).first, Kind::missing);
  EXPECT_EQ(dir.list(), std::vector<std::string>{"a.txt"});  // no temporary file left
}

TEST_F(ConfinedDirTest, NamesAreOneComponent) {
  const ConfinedDir dir = ConfinedDir::open_root(root, "root");
  for (const std::string& name :
       {std::string(""), std::string("."), std::string(".."), std::string("../victim.txt"),
        std::string("a/b"), std::string("a\0b", 3), std::string(256, 'n')}) {
    EXPECT_EQ(refusal([&] { dir.write_file(name, std::string_view("x")); }).first, Kind::forbidden)
        << name;
    EXPECT_EQ(refusal([&] { (void)dir.make_subdir(name); }).first, Kind::forbidden) << name;
  }
  EXPECT_TRUE(fs::is_empty(root));
}

TEST_F(ConfinedDirTest, LinksAreNeverFollowed) {
  const ConfinedDir dir = ConfinedDir::open_root(root, "root");
  fs::create_symlink(outside / "victim.txt", root / "target.txt");
  fs::create_symlink(outside, root / "sub");
  // A link at the target: refused, the victim untouched.
  const auto [kind, message] =
      refusal([&] { dir.write_file("target.txt", std::string_view("x")); });
  EXPECT_EQ(kind, Kind::forbidden);
  EXPECT_NE(message.find("symlink"), std::string::npos) << message;
  EXPECT_EQ(refusal([&] { (void)dir.read_file("target.txt", 100); }).first, Kind::forbidden);
  // A link as a folder: refused whether it is opened or "created".
  EXPECT_EQ(refusal([&] { (void)dir.subdir("sub"); }).first, Kind::forbidden);
  const auto [make_kind, make_message] = refusal([&] { (void)dir.make_subdir("sub"); });
  EXPECT_EQ(make_kind, Kind::forbidden);
  EXPECT_NE(make_message.find("symlink"), std::string::npos) << make_message;
  EXPECT_TRUE(dir.contains("sub"));
  // remove_tree removes the links themselves, never what they point at.
  fs::create_directories(root / "tree" / "deeper");
  fs::create_symlink(outside, root / "tree" / "deeper" / "escape");
  fs::create_symlink(outside / "victim.txt", root / "tree" / "file-link");
  dir.remove_tree("tree");
  dir.remove_tree("sub");
  dir.remove_tree("target.txt");
  dir.remove_tree("not-there");  // nothing to do
  EXPECT_TRUE(fs::is_empty(root));
  EXPECT_EQ(text_of(outside / "victim.txt"), "precious");
  EXPECT_EQ(std::distance(fs::directory_iterator(outside), fs::directory_iterator()), 1);
}

TEST_F(ConfinedDirTest, AFifoOrAFolderIsNoFileToRead) {
  const ConfinedDir dir = ConfinedDir::open_root(root, "root");
  ASSERT_EQ(::mkfifo((root / "fifo").c_str(), 0600), 0);
  fs::create_directories(root / "folder");
  EXPECT_EQ(refusal([&] { (void)dir.read_file("fifo", 100); }).first, Kind::forbidden);
  EXPECT_NE(refusal([&] { (void)dir.read_file("folder", 100); }).first, Kind::other);
  EXPECT_EQ(refusal([&] { dir.write_file("fifo", std::string_view("x")); }).first, Kind::forbidden);
}

TEST_F(ConfinedDirTest, PendingFilesAppearOnlyWhenCommitted) {
  const ConfinedDir dir = ConfinedDir::open_root(root, "root");
  {
    ConfinedDir::PendingFile kept = dir.prepare_file("kept", [](std::ostream& o) { o << "k"; });
    ConfinedDir::PendingFile dropped =
        dir.prepare_file("dropped", [](std::ostream& o) { o << "d"; });
    EXPECT_FALSE(dir.contains("kept"));
    kept.commit();
  }
  EXPECT_EQ(dir.list(), std::vector<std::string>{"kept"});
  // A writer that throws leaves nothing behind.
  EXPECT_THROW(dir.write_file("broken", [](std::ostream&) { throw std::runtime_error("no"); }),
               std::runtime_error);
  EXPECT_EQ(dir.list(), std::vector<std::string>{"kept"});
}

TEST_F(ConfinedDirTest, FoldersAreCreatedMovedAndNeverMovedOverAnother) {
  const ConfinedDir dir = ConfinedDir::open_root(root, "root");
  {
    const ConfinedDir staging = dir.make_subdir(".staging", /*exclusive=*/true);
    staging.write_file("f", std::string_view("1"));
  }
  EXPECT_EQ(refusal([&] { (void)dir.make_subdir(".staging", true); }).first, Kind::exists);
  fs::create_directories(root / "taken");
  EXPECT_EQ(refusal([&] { dir.rename_to(".staging", dir, "taken"); }).first, Kind::exists);
  dir.rename_to(".staging", dir, "published");
  EXPECT_EQ(dir.subdir("published").read_file("f", 10), "1");
  EXPECT_EQ(dir.list(), (std::vector<std::string>{"published", "taken"}));
}

TEST(Sha256, MatchesTheStandardsVectorsAndEveryPaddingBoundary) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1'000'000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Lengths around the 56- and 64-byte boundaries of the padding (from Python's hashlib).
  const std::pair<int, const char*> boundaries[] = {
      {55, "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318"},
      {56, "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a"},
      {63, "7d3e74a05d7db15bce4ad9ec0658ea98e3f06eeecf16b4c6fff2da457ddc2f34"},
      {64, "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb"},
      {65, "635361c48bb9eab14198e76ea8ab7f1a41685d6ad62aa9146d301d4f17eb0ae0"},
      {119, "31eba51c313a5c08226adf18d4a359cfdfd8d2e816b13f4af952f7ea6584dcfb"},
      {120, "2f3d335432c70b580af0e8e1b3674a7c020d683aa5f73aaaedfdc55af904c21c"},
      {128, "6836cf13bac400e9105071cd6af47084dfacad4e5e302c94bfed24e013afb73e"}};
  for (const auto& [length, digest] : boundaries)
    EXPECT_EQ(sha256_hex(std::string(static_cast<std::size_t>(length), 'a')), digest) << length;
}

}  // namespace
}  // namespace graspd
