// Closed-loop accuracy of planar MPAR on the simulated rig (the paper's experiment 3 ranges):
// the composed pipeline runs under mpar_launch in lock-step; the evaluator measures where the
// content corners truly land and writes a CSV, which this test checks against the targets.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <sstream>

#include <mpar/runtime/component.hpp>

namespace {

struct Row {
  std::size_t points = 0;
  double median_mm = 0, p95_mm = 0, max_mm = 0;
};

// method -> "by/bucket" -> row
std::map<std::string, std::map<std::string, Row>> read_csv(const std::string& path) {
  std::map<std::string, std::map<std::string, Row>> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string method, by, bucket, field;
    std::getline(s, method, ',');
    std::getline(s, by, ',');
    std::getline(s, bucket, ',');
    Row r;
    std::getline(s, field, ',');
    r.points = std::stoul(field);
    std::getline(s, field, ',');
    r.median_mm = std::stod(field);
    std::getline(s, field, ',');
    r.p95_mm = std::stod(field);
    std::getline(s, field, ',');
    r.max_mm = std::stod(field);
    out[method][by + "/" + bucket] = r;
  }
  return out;
}

int run_launch(const std::vector<std::string>& args, const std::string& log, int timeout_s) {
  const std::string exe = mpar::rt::executable_dir() + "/mpar_launch";
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<std::string> all{exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  const int pidfd = static_cast<int>(syscall(SYS_pidfd_open, pid, 0));
  pollfd p{pidfd, POLLIN, 0};
  if (poll(&p, 1, timeout_s * 1000) != 1) {
    kill(pid, SIGINT);  // the launcher stops its children
  }
  close(pidfd);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(PlanarClosedLoop, Experiment3AccuracyBothMethods) {
  const std::string dir = ::testing::TempDir() + "planar_closed_loop_" + std::to_string(getpid());
  const std::string log = dir + ".log";
  const int code = run_launch({std::string(MPAR_BRINGUP_DIR) + "/sim_planar.launch.yaml", "frames:=324",
                               "output_dir:=" + dir, "ns:=/closed_loop_test"},
                              log, 600);
  ASSERT_EQ(code, 0) << slurp(log);
  const auto table = read_csv(dir + "/projection_error.csv");
  ASSERT_EQ(table.count("pose/tracking"), 1u) << slurp(log);
  ASSERT_EQ(table.count("homography/pose/tracking"), 1u) << slurp(log);
  std::printf("%s\n", slurp(dir + "/projection_error.csv").c_str());

  // The projector showed the content (not the fail-safe) for nearly every frame: only the
  // first frames before tracking starts, and pose jumps between sweep poses, may be dark.
  const auto& projector = table.at("projector");
  EXPECT_GT(projector.at("frames/content").points, 300u);
  EXPECT_LT(projector.at("frames/fail_safe").points, 10u);

  // Every distance 90..140 cm and angle -40..+40 deg of the sweep was measured.
  for (const char* d : {"90cm", "100cm", "110cm", "120cm", "130cm", "140cm"}) {
    EXPECT_GT(table.at("pose/tracking").count(std::string("distance/") + d), 0u) << d;
  }
  for (const char* a : {"-40deg", "-20deg", "+0deg", "+20deg", "+40deg"}) {
    EXPECT_GT(table.at("pose/tracking").count(std::string("angle/") + a), 0u) << a;
  }
  // Targets (issue 4): refined (default) method median <= 1.0 mm, p95 <= 3.0 mm.
  const Row refined = table.at("pose/tracking").at("all/all");
  EXPECT_GT(refined.points, 1000u);
  EXPECT_LE(refined.median_mm, 1.0);
  EXPECT_LE(refined.p95_mm, 3.0);
  // The paper's homography method is measured in the same run; it must at least track.
  const Row homography = table.at("homography/pose/tracking").at("all/all");
  EXPECT_GT(homography.points, 1000u);
  EXPECT_LE(homography.median_mm, 5.0);
}

TEST(PlanarClosedLoop, OccludedTagsDarkenTheProjectorAndTrackingRecovers) {
  const std::string dir = ::testing::TempDir() + "planar_occlusion_" + std::to_string(getpid());
  const std::string log = dir + ".log";
  // Sim time 4..5 s is frames 120..149 of the 30 Hz sweep.
  const int code = run_launch({std::string(MPAR_BRINGUP_DIR) + "/sim_planar.launch.yaml", "frames:=240",
                               "output_dir:=" + dir, "ns:=/occlusion_test", "occlusion_intervals_s:=[4.0, 5.0]"},
                              log, 600);
  ASSERT_EQ(code, 0) << slurp(log);
  const auto table = read_csv(dir + "/projection_error.csv");
  const auto& projector = table.at("projector");
  // 30 occluded frames: each is answered with a dark frame (tracking is lost at once, well
  // within the 0.15 s staleness bound), and content comes back for the 90 frames after.
  EXPECT_GE(projector.at("frames/fail_safe").points, 28u);
  EXPECT_LE(projector.at("frames/fail_safe").points, 34u);
  EXPECT_GE(projector.at("frames/content").points, 200u);
  const std::string out = slurp(log);
  EXPECT_NE(out.find("fail-safe (dark frame)"), std::string::npos) << out;
  EXPECT_NE(out.find("pose/tracking: 240 frames evaluated, 30 lost"), std::string::npos) << out;
  // Accuracy after recovery is as good as before.
  EXPECT_LE(table.at("pose/tracking").at("all/all").p95_mm, 3.0);
}
