// The key file of the authenticated agent link (sil/net/link_keys.hpp): what `antsm keygen`
// writes is read back, the file's mode is enforced, every malformed entry is refused with the
// file, the field and what was expected (never the key's digits), and the SIL's derived keys
// are a pure function of the seed.
#include "sil/net/link_keys.hpp"

#include "tests/support/scratch_path.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace antsm::sil {
namespace keys_test {
namespace {

namespace fs = std::filesystem;

const std::string kKey(64, 'a');  // 0xaa...

// Writes text with mode 0600 and returns the error read_key_file gives ("" if none).
std::string error_of(const std::string& text,
                     fs::perms perms = fs::perms::owner_read | fs::perms::owner_write) {
  const fs::path p = test::scratch_path("keys.toml");
  std::ofstream(p) << text;
  fs::permissions(p, perms);
  std::string e;
  try {
    (void)read_key_file(p);
  } catch (const KeyFileError& x) {
    e = x.what();
  }
  fs::remove(p);
  return e;
}

std::string link(const std::string& from, const std::string& to, const std::string& key) {
  return "\n[[link]]\nfrom = " + from + "\nto = " + to + "\nkey = \"" + key + "\"\n";
}

const std::string kHead = "format = \"antsm-link-keys-1\"\n";

TEST(LinkKeys, WrittenFilesAreReadBackWithMode0600) {
  const Keyring keys = random_keyring({0, 1, 2});
  ASSERT_EQ(keys.entries().size(), 6U);  // every directed pair
  const fs::path p = test::scratch_path("keys.toml");
  write_key_file(p, keys);
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777U, 0600U);
  const Keyring back = read_key_file(p);
  ASSERT_EQ(back.entries().size(), 6U);
  for (const LinkKeyEntry& e : keys.entries()) {
    ASSERT_NE(back.find(e.from, e.to), nullptr);
    EXPECT_EQ(*back.find(e.from, e.to), e.key);
  }
  EXPECT_NE(*keys.find(0, 1), *keys.find(1, 0));  // a key per direction
  fs::remove(p);
}

TEST(LinkKeys, AFileOthersMayReadIsRefused) {
  const std::string text = kHead + link("1", "2", kKey);
  EXPECT_EQ(error_of(text), "");
  const std::string e = error_of(text, fs::perms::owner_read | fs::perms::owner_write |
                                           fs::perms::group_read | fs::perms::others_read);
  EXPECT_NE(e.find("mode is 0644"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 0600"), std::string::npos) << e;
}

TEST(LinkKeys, MalformedEntriesNameTheFieldAndWhatWasExpected) {
  EXPECT_NE(error_of(link("1", "2", kKey)).find("format = (none)"), std::string::npos);
  EXPECT_NE(error_of(kHead).find("no [[link]] tables"), std::string::npos);
  EXPECT_NE(error_of(kHead + link("300", "2", kKey))
                .find("link[0].from = 300: expected an agent index 0-255"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + link("1", "1", kKey)).find("expected two different agents"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + link("1", "2", kKey) + link("1", "2", kKey)).find("appears twice"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + "\n[[link]]\nto = 2\nkey = \"" + kKey + "\"\n")
                .find("link[0].from is missing"),
            std::string::npos);
  EXPECT_NE(
      error_of(kHead + "\n[[link]]\nfrom = 1\nto = 2\nkye = 3\n").find("unknown key 'link[0].kye'"),
      std::string::npos);
  EXPECT_NE(error_of(kHead + "extra = 1\n" + link("1", "2", kKey)).find("unknown key 'extra'"),
            std::string::npos);
  EXPECT_NE(error_of("format = \n").find("keys.toml:1"), std::string::npos);  // TOML syntax
  // A malformed key: its length is named, its characters never are.
  const std::string secretish = std::string(63, 'b') + "z";
  const std::string e = error_of(kHead + link("1", "2", secretish));
  EXPECT_NE(e.find("link[0].key (64 characters, value not shown)"), std::string::npos) << e;
  EXPECT_EQ(e.find("bbbb"), std::string::npos) << e;
  EXPECT_NE(error_of(kHead + link("1", "2", "ab")).find("expected 64 hex digits"),
            std::string::npos);
}

TEST(LinkKeys, DerivedKeysAreAPureFunctionOfTheSeed) {
  const Keyring a = derived_keyring(42, {0, 1, 2});
  const Keyring b = derived_keyring(42, {0, 1, 2});
  const Keyring c = derived_keyring(43, {0, 1, 2});
  for (const LinkKeyEntry& e : a.entries()) {
    EXPECT_EQ(*b.find(e.from, e.to), e.key);
    EXPECT_NE(*c.find(e.from, e.to), e.key);
  }
  EXPECT_NE(*a.find(0, 1), *a.find(1, 0));
  EXPECT_EQ(a.find(1, 1), nullptr);
}

}  // namespace
}  // namespace keys_test
}  // namespace antsm::sil
