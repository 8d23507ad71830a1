// SPDX-License-Identifier: Apache-2.0
// Crash safety: a writer killed with SIGKILL leaves every completed chunk recoverable; a writer
// hitting "disk full" reports an I/O status.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>

#include "mpar/bag/reader.hpp"
#include "mpar/bag/recover.hpp"
#include "mpar/bag/writer.hpp"
#include "test_util.hpp"

namespace mpar::bag {
namespace {

std::vector<uint8_t> payload(uint32_t seq) {
  std::vector<uint8_t> p(700 + seq % 300);
  for (size_t i = 0; i < p.size(); ++i) p[i] = static_cast<uint8_t>((seq * 31 + i * 7) % 13);
  return p;
}

struct Progress {
  uint32_t chunks = 0;
  uint64_t messages_in_chunks = 0;
};

[[noreturn]] void child_writer(const std::string& path, int report_fd, bool background) {
  McapWriter w;
  WriterOptions o;
  o.background_thread = background;
  o.compression = Compression::kZstd;
  o.chunk_size_bytes = 32 * 1024;
  if (!w.open(path, o).ok()) _exit(2);
  const auto s = w.add_schema("std_msgs/msg/String", "ros2msg", "string data\n");
  const auto c = w.add_channel("/chatter", s.value, "cdr", {});
  uint32_t reported = 0;
  for (uint32_t seq = 0; seq < 5000000; ++seq) {
    const auto p = payload(seq);
    if (!w.write(c.value, seq, 1000000ull * seq, 1000000ull * seq, p).ok()) _exit(3);
    if (w.completed_chunks() != reported) {
      reported = w.completed_chunks();
      const Progress pr{reported, w.completed_messages()};
      if (write(report_fd, &pr, sizeof pr) != static_cast<ssize_t>(sizeof pr)) _exit(4);
    }
  }
  _exit(0);
}

class Crash : public ::testing::TestWithParam<bool> {};

TEST_P(Crash, SigkillWhileWritingKeepsEveryCompletedChunk) {
  constexpr uint32_t kChunks = 8;
  testing::TempDir dir;
  const std::string path = dir.file("killed.mcap");
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(fds[0]);
    child_writer(path, fds[1], GetParam());
  }
  close(fds[1]);
  Progress pr;
  bool got = false;
  while (read(fds[0], &pr, sizeof pr) == static_cast<ssize_t>(sizeof pr)) {
    if (pr.chunks >= kChunks) {
      got = true;
      break;
    }
  }
  kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  close(fds[0]);
  ASSERT_TRUE(got) << "child stopped early, exit status " << status;
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

  McapReader raw;
  const Status rs = raw.open(path);
  EXPECT_EQ(rs.code, ErrorCode::kTruncated) << rs.to_string();

  const std::string fixed = dir.file("recovered.mcap");
  const auto rec = recover(path, fixed);
  ASSERT_TRUE(rec.ok()) << rec.status.to_string();
  EXPECT_GE(rec.value.chunks_kept, kChunks);
  EXPECT_GE(rec.value.messages_kept, pr.messages_in_chunks);
  EXPECT_EQ(rec.value.schemas_kept, 1u);
  EXPECT_EQ(rec.value.channels_kept, 1u);
  EXPECT_EQ(rec.value.valid_until_offset + rec.value.tail_bytes_discarded, rec.value.input_bytes);

  McapReader r;
  ASSERT_TRUE(r.open(fixed).ok());
  EXPECT_TRUE(r.indexed()) << r.summary_status().to_string();
  EXPECT_EQ(r.statistics().message_count, rec.value.messages_kept);
  uint32_t next = 0;
  bool payload_ok = true;
  ASSERT_TRUE(r.read_messages({}, [&](const MessageView& v) {
                 payload_ok =
                     payload_ok && v.sequence == next && std::vector<uint8_t>(v.data, v.data + v.size) == payload(next);
                 ++next;
                 return true;
               }).ok());
  EXPECT_TRUE(payload_ok);
  EXPECT_EQ(next, rec.value.messages_kept);
}

INSTANTIATE_TEST_SUITE_P(Threading, Crash, ::testing::Bool(),
                         [](const auto& info) { return std::string(info.param ? "background" : "inline"); });

TEST(DiskFull, IoStatusAndTheRestRecovers) {
  testing::TempDir dir;
  const std::string path = dir.file("full.mcap");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // A 256 KiB file size limit makes write() fail with EFBIG, as a full disk fails with ENOSPC.
    signal(SIGXFSZ, SIG_IGN);
    rlimit lim{256 * 1024, 256 * 1024};
    if (setrlimit(RLIMIT_FSIZE, &lim) != 0) _exit(10);
    McapWriter w;
    WriterOptions o;
    o.compression = Compression::kNone;
    o.chunk_size_bytes = 16 * 1024;
    if (!w.open(path, o).ok()) _exit(11);
    const auto c = w.add_channel("/x", 0, "cdr", {});
    for (uint32_t seq = 0; seq < 100000; ++seq) {
      const Status s = w.write(c.value, seq, seq, seq, payload(seq));
      if (!s.ok()) {
        const bool good = s.code == ErrorCode::kIo && s.message.find("File too large") != std::string::npos &&
                          w.write(c.value, seq, seq, seq, payload(seq)).code == ErrorCode::kIo;
        _exit(good ? 0 : 12);
      }
    }
    _exit(13);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const auto rec = recover(path, dir.file("r.mcap"));
  ASSERT_TRUE(rec.ok()) << rec.status.to_string();
  EXPECT_GE(rec.value.chunks_kept, 10u);
  EXPECT_FALSE(rec.value.tail_reason.empty());
}

TEST(Recover, CleanFileKeepsEverything) {
  testing::TempDir dir;
  const auto msgs = testing::write_test_bag(dir.file("a.mcap"), Compression::kLz4, 4096, 200);
  const auto rec = recover(dir.file("a.mcap"), dir.file("b.mcap"));
  ASSERT_TRUE(rec.ok());
  EXPECT_EQ(rec.value.messages_kept, 200u);
  EXPECT_EQ(rec.value.chunks_discarded, 0u);
  EXPECT_EQ(rec.value.tail_bytes_discarded, 0u);
  EXPECT_TRUE(rec.value.tail_reason.empty());
  McapReader r;
  ASSERT_TRUE(r.open(dir.file("b.mcap")).ok());
  std::vector<testing::Msg> got;
  ASSERT_TRUE(testing::read_all(r, {}, got).ok());
  EXPECT_TRUE(got == msgs);
}

TEST(Recover, CorruptMiddleChunkIsDroppedAndCounted) {
  testing::TempDir dir;
  testing::write_test_bag(dir.file("a.mcap"), Compression::kNone, 4096, 200);
  McapReader r0;
  ASSERT_TRUE(r0.open(dir.file("a.mcap")).ok());
  const auto ci = r0.chunk_indexes()[5];
  uint64_t in_chunk = 0;
  ASSERT_TRUE(r0.read_messages({ci.message_start_time, ci.message_end_time + 1, {}}, [&](const MessageView&) {
                  ++in_chunk;
                  return true;
                }).ok());
  auto b = testing::read_bytes(dir.file("a.mcap"));
  b[ci.chunk_start_offset + ci.chunk_length - 2] ^= 0xFF;
  testing::write_bytes(dir.file("c.mcap"), b);
  const auto rec = recover(dir.file("c.mcap"), dir.file("d.mcap"));
  ASSERT_TRUE(rec.ok());
  EXPECT_EQ(rec.value.chunks_discarded, 1u);
  EXPECT_EQ(rec.value.chunks_kept, r0.chunk_indexes().size() - 1);
  EXPECT_LT(rec.value.messages_kept, 200u);
  EXPECT_GE(rec.value.messages_kept + in_chunk, 200u);  // the window may hold neighbours' messages
}

TEST(Recover, NotAnMcapFileIsAnError) {
  testing::TempDir dir;
  testing::write_bytes(dir.file("x"), {1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  const auto rec = recover(dir.file("x"), dir.file("y"));
  EXPECT_EQ(rec.status.code, ErrorCode::kBadMagic);
}

}  // namespace
}  // namespace mpar::bag
