// The headless runs' output: frame times that end exactly at the duration, an output folder emptied of an
// earlier run's frames (and nothing else), and a statistics row whose failed write is reported.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/frame_writer.h"

namespace sph {
namespace {

TEST(FrameTimes, ARunSimulatesExactlyItsDuration) {
  // Shorter than one frame: one frame, ending at the duration (not at 1 / rate, 1000 s here).
  const FrameTimes tiny{0.001, 0.001};
  EXPECT_EQ(tiny.count(), 1);
  EXPECT_DOUBLE_EQ(tiny.time(tiny.count()), 0.001);
  // 0.02 s at 30 fps: one frame of 0.02 s, not 1/30.
  const FrameTimes short_{0.02, 30.0};
  EXPECT_EQ(short_.count(), 1);
  EXPECT_DOUBLE_EQ(short_.time(1), 0.02);
  // A whole number of frames stays that number despite rounding (0.1 * 30 = 3.0000000000000004).
  const FrameTimes whole{0.1, 30.0};
  EXPECT_EQ(whole.count(), 3);
  EXPECT_DOUBLE_EQ(whole.time(2), 2.0 / 30.0);
  EXPECT_DOUBLE_EQ(whole.time(3), 0.1);
  // A last frame shorter than the others.
  const FrameTimes ragged{0.25, 10.0};
  EXPECT_EQ(ragged.count(), 3);
  EXPECT_DOUBLE_EQ(ragged.time(2), 0.2);
  EXPECT_DOUBLE_EQ(ragged.time(3), 0.25);
}

TEST(OutputFolder, RemovesOnlyAnEarlierRunsFiles) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "teapour_output_folder_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* name : {"frame_00000.ply", "frame_00123.ply", "frame_00007.ply.tmp", "stats.csv", "notes.txt", "my_frame.ply"})
    std::ofstream(dir / name) << "x";
  auto removed = prepareOutputFolder(dir.string(), {"frame_", "stats"}, {".ply", ".ply.tmp", ".csv"});
  ASSERT_TRUE(removed.ok()) << removed.message();
  EXPECT_EQ(removed.value(), 4);
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_TRUE(fs::exists(dir / "my_frame.ply"));
  EXPECT_FALSE(fs::exists(dir / "frame_00123.ply"));
  EXPECT_FALSE(fs::exists(dir / "stats.csv"));
  // A path that is a file is refused with the fix.
  auto onFile = prepareOutputFolder((dir / "notes.txt").string(), {"frame_"}, {".ply"});
  ASSERT_FALSE(onFile.ok());
  EXPECT_NE(onFile.message().find("exists and is not a folder; choose another --out"), std::string::npos) << onFile.message();
  fs::remove_all(dir);
}

TEST(StatsCsv, AFailedWriteIsReportedWithTheFile) {
  // /dev/full accepts the open and fails every write with ENOSPC, as a full disk does.
  ASSERT_TRUE(std::filesystem::exists("/dev/full"));
  StatsCsv csv;
  ASSERT_TRUE(csv.open("/dev/full", {}).ok());
  auto written = csv.write(FrameStats{}, {});
  ASSERT_FALSE(written.ok());
  EXPECT_NE(written.message().find("/dev/full: write failed"), std::string::npos) << written.message();
}

}  // namespace
}  // namespace sph
