// `granular render` through its CLI11 subcommand (cli/cmd_render.cpp), the same entry point
// as the binary: the error messages users see, --all, --panel, --backend.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>

#include "commands.hpp"
#include "h5.hpp"
#include "image.hpp"
#include "render_job.hpp"
#include "snapshot_fixture.hpp"

// Defined by cli/main.cpp in the binary.
namespace granular::cli {
Action g_action;
std::string g_command_line;
}  // namespace granular::cli

namespace {

// Parses `granular render ARGS` and runs its action as main() does; rethrows what the
// subcommand throws (main prints it as "granular: error: ...").
void granular_render(const std::string& args) {
  granular::cli::g_action = nullptr;
  CLI::App app("granular");
  app.require_subcommand(1);
  register_render(app);
  app.parse("render " + args, false);
  ASSERT_TRUE(granular::cli::g_action);
  EXPECT_EQ(granular::cli::g_action(), 0);
}

std::string error_of(const std::string& args) {
  try {
    granular_render(args);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

}  // namespace

TEST(RenderCli, WritesThePngAtTheRequestedSize) {
  const std::string in = fixture::write(tmp("cli_one.h5")), out = tmp("cli_one.png");
  std::filesystem::remove(out);
  granular_render(in + " --frame 0 -o " + out + " --width 300 --height 200 --backend egl");
  const auto img = granular::render::read_png(out);
  EXPECT_EQ(img.width, 300);
  EXPECT_EQ(img.height, 200);
}

TEST(RenderCli, BadSnapshotPathNamesTheFile) {
  // A name of this test's own, removed first: /tmp is shared with other programs.
  const std::string out = tmp("render_cli_bad_snapshot_path.png");
  std::filesystem::remove(out);
  const std::string msg = error_of("/no/such/dir/run.h5 -o " + out);
  EXPECT_NE(msg.find("/no/such/dir/run.h5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(RenderCli, FrameOutOfRangeSaysHowManyFrames) {
  const std::string in = fixture::write(tmp("cli_range.h5"), 2);
  const std::string msg = error_of(in + " --frame 7 -o " + tmp("x.png"));
  EXPECT_NE(msg.find(in), std::string::npos) << msg;
  EXPECT_NE(msg.find("frame 7 out of range (file has 2 frames)"), std::string::npos) << msg;
}

TEST(RenderCli, FileWithoutVelocitiesIsRefused) {
  const std::string in = fixture::write(tmp("cli_novel.h5"));
  {
    auto root = granular::h5::open_file(in, granular::h5::Mode::read_write);
    ASSERT_GE(H5Ldelete(root.id(), "particles/all/velocity", H5P_DEFAULT), 0);
  }
  for (const std::string mode : {"--frame 0", "--all"}) {
    const std::string msg = error_of(in + " " + mode + " -o " + tmp("novel_out"));
    EXPECT_NE(msg.find(in), std::string::npos) << msg;
    EXPECT_NE(msg.find("velocity"), std::string::npos) << msg;
    EXPECT_NE(msg.find("no velocities"), std::string::npos) << msg;
  }
}

TEST(RenderCli, AllWritesOneDistinctPngPerFrame) {
  const std::string in = fixture::write(tmp("cli_movie.h5"), 3, 1.0), dir = tmp("cli_movie");
  std::filesystem::remove_all(dir);
  granular_render(in + " --all -o " + dir + " --width 120 --height 140");
  std::vector<granular::render::Image> frames;
  for (long k = 0; k < 3; ++k) frames.push_back(granular::render::read_png(dir + "/" + granular::render::movie_frame_name(k)));
  EXPECT_FALSE(std::filesystem::exists(dir + "/" + granular::render::movie_frame_name(3)));
  for (const auto& f : frames) EXPECT_EQ(f.width, 120);
  EXPECT_NE(frames[0].rgba, frames[1].rgba);  // particles moved by 1 between frames
  EXPECT_NE(frames[1].rgba, frames[2].rgba);
}

TEST(RenderCli, TwoPanelsMakeOneImage) {
  const std::string a = fixture::write(tmp("cli_pa.h5")), b = fixture::write(tmp("cli_pb.h5"), 2);
  const std::string out = tmp("cli_panels.png");
  granular_render("--panel " + a + ":0 --panel " + b + ":1 -o " + out + " --width 400 --height 220");
  EXPECT_EQ(granular::render::read_png(out).width, 400);
  const std::string msg = error_of("--panel " + b + ":5 --panel " + a + ":0 -o " + out);
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
}

TEST(RenderCli, RejectsBadOptions) {
  const std::string in = fixture::write(tmp("cli_bad.h5"));
  EXPECT_THROW(granular_render(in + " -o " + tmp("x.png") + " --backend vulkan"), CLI::ValidationError);
  EXPECT_THROW(granular_render(in + " --all --frame 0 -o " + tmp("x")), CLI::ExcludesError);
  EXPECT_NE(error_of(in).find("-o OUT.png"), std::string::npos);
  EXPECT_NE(error_of("-o " + tmp("x.png")).find("SNAPSHOT.h5"), std::string::npos);
  EXPECT_NE(error_of(in + " --panel " + in + ":0 -o " + tmp("x.png")).find("either"), std::string::npos);
}

TEST(RenderCli, ListPrintsOneLinePerFrame) {
  const std::string in = fixture::write(tmp("cli_list.h5"), 2);
  ::testing::internal::CaptureStdout();
  granular_render(in + " --list");
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("decreasing"), std::string::npos) << out;
  EXPECT_NE(out.find("increasing"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 3) << out;  // header + 2 frames
}
