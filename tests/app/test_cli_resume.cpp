// `glint render` stopped by a scheduler: SIGTERM and SIGHUP save the partial image and the
// resume state (exit 128 + signal); --checkpoint saves both periodically, so a render
// killed with SIGKILL loses at most one interval; --resume continues either to the image
// of an uninterrupted render, bit for bit; a resume with other arguments fails naming the
// field; merge refuses interrupted parts unless --allow-interrupted.
#include "support/cli.h"
#include "support/scratch.h"

#include <glint/io/image.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

namespace glint {
namespace {

namespace fs = std::filesystem;
const std::string kCornell = GLINT_SOURCE_DIR "/scenes/cornell-box.xml";
// A render of a few seconds on 2 cores: long enough to be stopped mid-way.
const std::string kBase = "render '" + kCornell + "' -D res=64 --spp 400 --seed 9 --no-png";
const std::string kArgs = kBase + " --threads 2";

// Starts `glint <args>`, waits until the shell condition `ready` holds, sends `signal`,
// and returns the exit status (the log in `log`).
int run_and_signal(const std::string& dir, const std::string& args, const std::string& ready,
                   const std::string& signal, const std::string& log) {
  const std::string status_file = dir + "/status";
  fs::remove(status_file);
  {
    std::ofstream sh(dir + "/stop.sh");
    sh << "'" << GLINT_CLI_PATH << "' " << args << " > '" << log << "' 2>&1 & pid=$!\n"
       << "for i in $(seq 1200); do " << ready << " && break; sleep 0.05; done\n"
       << "kill -" << signal << " $pid; wait $pid; echo $? > '" << status_file << "'\n";
  }
  if (std::system(("bash '" + dir + "/stop.sh'").c_str()) != 0) return -1;
  return std::stoi(test::read_text(status_file));
}

// Rendering has begun: the scene is loaded, and `seconds` later.
std::string rendering(const std::string& log, double seconds = 0.4) {
  return "grep -q 'loaded in' '" + log + "' && sleep " + std::to_string(seconds);
}

bool same_pixels(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

// The uninterrupted render of kArgs (no --checkpoint), once per test binary run.
const Image& reference() {
  static const Image image = [] {
    const std::string dir = test::scratch_dir("cli_resume_reference");
    const std::string exr = dir + "/reference.exr";
    EXPECT_EQ(test::run_cli(kArgs + " -q -o '" + exr + "'", dir + "/log.txt"), 0);
    EXPECT_FALSE(fs::exists(exr + ".checkpoint"));
    return read_image(exr);
  }();
  return image;
}

void expect_partial(const std::string& exr, const std::string& log, const std::string& signal) {
  ImageFileInfo info;
  const Image img = read_image(exr, &info);
  EXPECT_EQ(img.width, 64);
  EXPECT_EQ(info.metadata["glint:interrupted"], "true");
  EXPECT_EQ(info.metadata["glint:checkpoint"], exr + ".checkpoint");
  EXPECT_LT(std::stoi(info.metadata["glint:spp"]), 400);
  EXPECT_CONTAINS(test::read_text(log), "interrupted by " + signal + ", saved the partial image " + exr);
  EXPECT_TRUE(fs::exists(exr + ".checkpoint"));
  double sum = 0.0;
  for (float v : img.pixels) sum += v;
  EXPECT_GT(sum, 0.0);
}

// --resume with the same arguments finishes the render: the reference's pixels, no
// resume state left behind.
void expect_resumes_to_reference(const std::string& exr, const std::string& extra) {
  const std::string log = exr + ".resume.log";
  ASSERT_EQ(test::run_cli(kBase + extra + " --resume -o '" + exr + "'", log), 0) << test::read_text(log);
  EXPECT_CONTAINS(test::read_text(log), "glint: resuming " + exr + ".checkpoint at ");
  ImageFileInfo info;
  const Image img = read_image(exr, &info);
  EXPECT_EQ(info.metadata["glint:spp"], "400");
  EXPECT_EQ(info.metadata.count("glint:interrupted"), 0u);
  EXPECT_TRUE(same_pixels(img, reference())) << "resumed render differs from the uninterrupted one";
  EXPECT_FALSE(fs::exists(exr + ".checkpoint"));
}

TEST(CliResume, SigtermSavesThePartialImageAndResumesToTheSameImage) {
  const std::string dir = test::scratch_dir("cli_resume");
  const std::string exr = dir + "/term.exr", log = dir + "/log.txt";
  // Stopped once a checkpoint shows a whole pass done (on a slow build, say a sanitized one,
  // 0.4 s may not be one), so the part has samples for merge to weigh (glint:spp >= 1).
  EXPECT_EQ(run_and_signal(dir, kArgs + " --checkpoint 0.1 -o '" + exr + "'", "[ -e '" + exr + ".checkpoint' ]",
                           "TERM", log),
            128 + 15)
      << test::read_text(log);
  expect_partial(exr, log, "SIGTERM");
  // A partial part is refused by merge unless asked.
  const std::string merged = dir + "/merged.exr", mlog = dir + "/merge.log";
  EXPECT_EQ(test::run_cli("merge --no-png -o '" + merged + "' '" + exr + "'", mlog), 2);
  EXPECT_CONTAINS(test::read_text(mlog), "is an interrupted render (glint:interrupted)");
  EXPECT_CONTAINS(test::read_text(mlog), "--allow-interrupted");
  EXPECT_FALSE(fs::exists(merged));
  EXPECT_EQ(test::run_cli("merge --no-png --allow-interrupted -o '" + merged + "' '" + exr + "'", mlog), 0)
      << test::read_text(mlog);
  expect_resumes_to_reference(exr, " --threads 2");
}

TEST(CliResume, SighupSavesThePartialImage) {
  const std::string dir = test::scratch_dir("cli_resume");
  const std::string exr = dir + "/hup.exr", log = dir + "/log.txt";
  EXPECT_EQ(run_and_signal(dir, kArgs + " -o '" + exr + "'", rendering(log), "HUP", log), 128 + 1)
      << test::read_text(log);
  expect_partial(exr, log, "SIGHUP");
}

TEST(CliResume, CheckpointedRenderKilledThenResumedGivesTheSameImage) {
  const std::string dir = test::scratch_dir("cli_resume");
  const std::string exr = dir + "/killed.exr", log = dir + "/log.txt";
  // SIGKILL (nothing is saved at the kill) once the first checkpoint is written: the
  // state, then the image (which the render writes only there before it ends).
  EXPECT_EQ(run_and_signal(dir, kArgs + " --checkpoint 0.2 -o '" + exr + "'", "[ -e '" + exr + "' ]",
                           "KILL", log), 128 + 9)
      << test::read_text(log);
  EXPECT_TRUE(fs::exists(exr + ".checkpoint"));
  ImageFileInfo info;
  read_image(exr, &info);  // the checkpoint's image: whole, marked interrupted
  EXPECT_EQ(info.metadata["glint:interrupted"], "true");
  EXPECT_LT(std::stoi(info.metadata["glint:spp"]), 400);
  // Resumed with other threads and checkpoints: neither changes the image.
  expect_resumes_to_reference(exr, " --threads 1 --checkpoint 0.1");
}

TEST(CliResume, ResumeWithOtherArgumentsFailsNamingTheField) {
  const std::string dir = test::scratch_dir("cli_resume");
  const std::string exr = dir + "/other.exr", log = dir + "/log.txt";
  EXPECT_EQ(test::run_cli(kArgs + " --resume -o '" + exr + "'", log), 2);
  EXPECT_CONTAINS(test::read_text(log), "other.exr.checkpoint: cannot read");
  EXPECT_EQ(run_and_signal(dir, kArgs + " -o '" + exr + "'", rendering(log), "TERM", log), 128 + 15)
      << test::read_text(log);
  const struct {
    std::string args, field;
  } cases[] = {{"-D res=64 --spp 400 --seed 10", "seed is '9' there, '10' here"},
               {"-D res=64 --spp 200 --seed 9", "spp is '400' there, '200' here"},
               {"-D res=64 -D max_depth=4 --spp 400 --seed 9", "defines is 'res=64' there, 'res=64 max_depth=4' here"},
               {"-D res=64 --spp 400 --seed 9 --direct light", "direct is 'mis' there, 'light' here"},
               {"-D res=64 --spp 400 --seed 9 --crop 0 0 8 8", "crop is '' there, '0 0 8 8' here"}};
  for (const auto& c : cases) {
    EXPECT_EQ(test::run_cli("render '" + kCornell + "' " + c.args + " --threads 2 --no-png --resume -o '" +
                            exr + "'", log), 2) << c.args;
    const std::string out = test::read_text(log);
    EXPECT_CONTAINS(out, "does not match this render: ");
    EXPECT_CONTAINS(out, c.field);
  }
  EXPECT_EQ(test::run_cli(kArgs + " --time 5 --resume -o '" + exr + "'", log), 2);
  EXPECT_CONTAINS(test::read_text(log), "--resume: not with --time");
  EXPECT_TRUE(fs::exists(exr + ".checkpoint")) << "a refused resume keeps the state";
}

}  // namespace
}  // namespace glint
