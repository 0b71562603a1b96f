// The one file policy of the scene loaders (scene_files.h): what is refused and why, the
// size bound, and how names are shown in messages.
#include "scene/scene_files.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "base/errors.h"

namespace umbra {
namespace {

namespace fs = std::filesystem;

class SceneFiles : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        folder = fs::temp_directory_path() / (std::string("umbra-scene-files-") + info->name());
        fs::remove_all(folder);
        fs::create_directories(folder);
    }
    void TearDown() override { fs::remove_all(folder); }

    // The message of the InputError that reading `file` within `limit` throws.
    std::string refusal(const fs::path& file, const ReadLimit& limit = kModelFileLimit) const {
        try {
            readFileBounded(file, "named.obj", limit);
            ADD_FAILURE() << "no error";
        } catch (const InputError& error) {
            return error.what();
        }
        return {};
    }

    fs::path folder;
};

TEST_F(SceneFiles, ReadsARegularFileWhole) {
    const std::string bytes("a\0b\nc", 5);
    std::ofstream(folder / "f.bin", std::ios::binary) << bytes;
    EXPECT_EQ(readFileBounded(folder / "f.bin", "f.bin", kModelFileLimit), bytes);
    std::ofstream(folder / "empty.bin", std::ios::binary).flush();
    EXPECT_EQ(readFileBounded(folder / "empty.bin", "empty.bin", kModelFileLimit), "");
}

TEST_F(SceneFiles, RefusesWhatIsNotARegularFileByName) {
    EXPECT_EQ(refusal(folder / "missing"), "named.obj: cannot read: No such file or directory");
    EXPECT_EQ(refusal(folder), "named.obj: cannot read: is a directory");
    // A FIFO is refused at once, without waiting for a writer; so is a device.
    ASSERT_EQ(::mkfifo((folder / "fifo").c_str(), 0600), 0);
    EXPECT_EQ(refusal(folder / "fifo"), "named.obj: cannot read: is not a regular file");
    EXPECT_EQ(refusal("/dev/zero"), "named.obj: cannot read: is not a regular file");
}

TEST_F(SceneFiles, RefusesAFileOverItsLimit) {
    std::ofstream(folder / "six.bin", std::ios::binary) << "123456";
    const ReadLimit five{5, "larger than 5 bytes, the limit for this test"};
    EXPECT_EQ(refusal(folder / "six.bin", five),
              "named.obj: cannot read: larger than 5 bytes, the limit for this test");
    EXPECT_EQ(readFileBounded(folder / "six.bin", "six.bin", ReadLimit{6, "unused"}), "123456");
    // Checked from the size before a byte is read: a sparse file uses no disk.
    std::ofstream(folder / "huge.json", std::ios::binary).flush();
    fs::resize_file(folder / "huge.json", kMaxSceneBytes + 1);
    EXPECT_EQ(refusal(folder / "huge.json", kSceneFileLimit),
              "named.obj: cannot read: larger than 256 MiB, the limit for a scene");
}

TEST_F(SceneFiles, MessagesAreOneLineWhateverTheName) {
    EXPECT_EQ(refusal(folder / "missing\nline"),
              "named.obj: cannot read: No such file or directory");
    try {
        readFileBounded(folder / "missing", "two\nlines.obj", kModelFileLimit);
        ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()),
                  "two?lines.obj: cannot read: No such file or directory");
    }
}

TEST(QuotedText, EscapesWhatIsNotPrintableAscii) {
    EXPECT_EQ(quotedText("plain name"), "\"plain name\"");
    EXPECT_EQ(quotedText("say \"hi\"\\"), R"("say \"hi\"\\")");
    EXPECT_EQ(quotedText("two\nlines\r\tand\x01"), R"("two\nlines\r\tand\x01")");
    EXPECT_EQ(quotedText("caf\xc3\xa9"), R"("caf\xc3\xa9")");
}

TEST(QuotedText, CutsLongTextShort) {
    const std::string shown = quotedText(std::string(1000, 'x'));
    EXPECT_EQ(shown, "\"" + std::string(60, 'x') + "...\"");
    // Escapes count as what they take in the message.
    EXPECT_LE(quotedText(std::string(1000, '\x01')).size(), 70u);
}

TEST(LowercaseExtension, PicksTheFormatWhateverTheCase) {
    EXPECT_EQ(lowercaseExtension("models/Scan.GLB"), ".glb");
    EXPECT_EQ(lowercaseExtension("a.b/noextension"), "");
}

}  // namespace
}  // namespace umbra
