// SPDX-License-Identifier: Apache-2.0
#pragma once
// Closed-loop test helpers: run a bringup under mpar_launch with a deadline, read the
// evaluator's projection_error.csv, and read any headed CSV (projection_check's) by column name.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <mpar/runtime/component.hpp>

namespace mpar_test {

struct Row {
  std::size_t points = 0;
  double median_mm = 0, p95_mm = 0, max_mm = 0;
};

// method -> "by/bucket" -> row
inline std::map<std::string, std::map<std::string, Row>> read_csv(const std::string& path) {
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

/// Starts `exe` with `args`, its stdout and stderr written to `log`.
// The cells of one CSV line; quoted cells unquoted ("" inside them is a quote).
inline std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// One row of a headed CSV: column name -> cell.
using CsvRow = std::map<std::string, std::string>;

// Every row of a CSV whose first line names the columns. A row with another number of cells is
// left out and described in `bad_rows` (callers assert it stays empty).
inline std::vector<CsvRow> read_csv_rows(const std::string& path, std::string& bad_rows) {
  std::ifstream in(path);
  std::string line;
  std::vector<CsvRow> rows;
  if (!std::getline(in, line)) return rows;
  const auto header = csv_cells(line);
  while (std::getline(in, line)) {
    const auto cells = csv_cells(line);
    if (cells.size() != header.size()) {
      bad_rows += path + ": a row of " + std::to_string(cells.size()) + " cells, header " +
                  std::to_string(header.size()) + "\n";
      continue;
    }
    CsvRow r;
    for (std::size_t i = 0; i < cells.size(); ++i) r[header[i]] = cells[i];
    rows.push_back(std::move(r));
  }
  return rows;
}

inline pid_t spawn_process(const std::string& exe, const std::vector<std::string>& args, const std::string& log) {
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
  return pid;
}

/// Waits for `pid` to exit (SIGINT after `timeout_s`, which a launcher passes to its children);
/// its exit code, or 128 + the signal that ended it.
inline int wait_process(pid_t pid, int timeout_s) {
  const int pidfd = static_cast<int>(syscall(SYS_pidfd_open, pid, 0));
  pollfd p{pidfd, POLLIN, 0};
  if (poll(&p, 1, timeout_s * 1000) != 1) {
    kill(pid, SIGINT);
  }
  close(pidfd);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline int run_launch(const std::vector<std::string>& args, const std::string& log, int timeout_s) {
  return wait_process(spawn_process(mpar::rt::executable_dir() + "/mpar_launch", args, log), timeout_s);
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace mpar_test
