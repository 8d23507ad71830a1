// SPDX-License-Identifier: Apache-2.0
// MPAR's MCAP reader against files written by @mcap/core (tests/mcap_interop/reader_matrix.js,
// ctest fixture mcap_reader_matrix): every layout the MCAP specification allows — with and
// without chunks, message indexes, chunk indexes, statistics, repeated schemas/channels in the
// summary, summary offsets, attachment and metadata indexes, padded records, a schemaless
// channel, messages outside chunks next to chunks, empty files — must read as exactly the
// messages written (count, per-topic counts, log-time order with file order for ties, payload
// CRC-32), with the attachments and metadata, and `info()` must agree; damaged files must give
// an error, never fewer messages. Each file is read through the summary and by a linear scan.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "mpar/bag/crc32.hpp"
#include "mpar/bag/reader.hpp"

namespace {

using namespace mpar::bag;

struct ExpectedMessage {
  std::string topic;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
  size_t size = 0;
  uint32_t crc = 0;
};

struct Corpus {
  std::string dir;
  YAML::Node manifest;  // JSON is YAML
  std::vector<ExpectedMessage> messages;
  std::map<std::string, YAML::Node> topics;  // topic -> {count, type, encoding}
};

const Corpus& corpus() {
  static const Corpus c = [] {
    Corpus k;
    const char* dir = std::getenv("MPAR_MCAP_READER_MATRIX");
    if (dir == nullptr) return k;
    k.dir = dir;
    k.manifest = YAML::LoadFile(k.dir + "/manifest.json");
    for (const auto& m : k.manifest["expected"]["messages"]) {
      k.messages.push_back({m["topic"].as<std::string>(), m["sequence"].as<uint32_t>(), m["log_time"].as<uint64_t>(),
                            m["publish_time"].as<uint64_t>(), m["size"].as<size_t>(), m["crc"].as<uint32_t>()});
    }
    for (const auto& t : k.manifest["expected"]["topics"]) {
      k.topics.emplace(t["topic"].as<std::string>(), static_cast<const YAML::Node&>(t));
    }
    return k;
  }();
  return c;
}

struct Got {
  std::vector<ExpectedMessage> messages;
  bool schemas_ok = true;
};

Status read(McapReader& r, const ReadFilter& f, Got& got, const std::map<std::string, YAML::Node>& topics) {
  got = {};
  return r.read_messages(f, [&](const MessageView& v) {
    got.messages.push_back(
        {v.channel->topic, v.sequence, v.log_time_ns, v.publish_time_ns, v.size, crc32(v.data, v.size)});
    const std::string type = topics.at(v.channel->topic)["type"].as<std::string>();
    got.schemas_ok =
        got.schemas_ok && (type.empty() ? v.schema == nullptr : v.schema != nullptr && v.schema->name == type);
    return true;
  });
}

void expect_same(const std::vector<ExpectedMessage>& want, const std::vector<ExpectedMessage>& got) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    const auto& a = want[i];
    const auto& b = got[i];
    ASSERT_TRUE(a.topic == b.topic && a.sequence == b.sequence && a.log_time == b.log_time &&
                a.publish_time == b.publish_time && a.size == b.size && a.crc == b.crc)
        << "message " << i << ": want " << a.topic << " #" << a.sequence << " t=" << a.log_time << " got " << b.topic
        << " #" << b.sequence << " t=" << b.log_time << " (size " << b.size << ")";
  }
}

// Everything a reader of a good file must report.
void check_good_file(McapReader& r, const YAML::Node& entry, bool use_summary) {
  const Corpus& c = corpus();
  const bool empty = entry["empty"] && entry["empty"].as<bool>();
  const std::vector<ExpectedMessage> none;
  const std::vector<ExpectedMessage>& want = empty ? none : c.messages;

  if (use_summary && entry["expect_indexed"]) {
    EXPECT_EQ(r.indexed(), entry["expect_indexed"].as<bool>()) << r.summary_status().to_string();
  }
  if (!use_summary) {
    EXPECT_FALSE(r.indexed());
  }

  // info(): what `mpar_bag info` prints and what the player plans from.
  const BagInfo info = r.info();
  EXPECT_EQ(info.message_count, want.size());
  EXPECT_EQ(r.statistics().message_count, want.size());
  std::map<std::string, uint64_t> want_topics, got_topics;
  for (const auto& t : entry["topics"]) {
    const std::string topic = t.as<std::string>();
    want_topics[topic] = empty ? 0 : c.topics.at(topic)["count"].as<uint64_t>();
  }
  if (!use_summary) {
    // Both writers put a channel into the data section with its first message: a channel
    // without messages is only in the summary, which a linear scan does not read.
    for (auto it = want_topics.begin(); it != want_topics.end();)
      it = it->second == 0 ? want_topics.erase(it) : std::next(it);
  }
  for (const auto& t : info.topics) {
    got_topics[t.topic] = t.message_count;
    const YAML::Node& e = c.topics.at(t.topic);
    EXPECT_EQ(t.type, e["type"].as<std::string>()) << t.topic;
    EXPECT_EQ(t.serialization_format, e["encoding"].as<std::string>()) << t.topic;
  }
  EXPECT_EQ(got_topics, want_topics);
  if (!want.empty()) {
    EXPECT_EQ(info.start_time_ns, c.messages.front().log_time);
    EXPECT_EQ(info.end_time_ns, c.messages.back().log_time);
  }
  EXPECT_NE(format_info(info).find("Messages:          " + std::to_string(want.size()) + "\n"), std::string::npos);

  // Every message, in log-time order, equal times in file order.
  Got got;
  Status s = read(r, {}, got, c.topics);
  ASSERT_TRUE(s.ok()) << s.to_string();
  expect_same(want, got.messages);
  EXPECT_TRUE(got.schemas_ok);

  // A time window and a topic subset: exactly those messages, same order.
  const YAML::Node& w = c.manifest["window"];
  ReadFilter f;
  f.start_time_ns = w["start"].as<uint64_t>();
  f.end_time_ns = w["end"].as<uint64_t>();
  for (const auto& t : w["topics"]) f.topics.push_back(t.as<std::string>());
  std::vector<ExpectedMessage> sub;
  for (const auto& m : want) {
    if (m.log_time >= f.start_time_ns && m.log_time < f.end_time_ns &&
        std::find(f.topics.begin(), f.topics.end(), m.topic) != f.topics.end()) {
      sub.push_back(m);
    }
  }
  s = read(r, f, got, c.topics);
  ASSERT_TRUE(s.ok()) << s.to_string();
  expect_same(sub, got.messages);

  // Stopping early delivers exactly what was asked for and is not an error.
  size_t n = 0;
  s = r.read_messages({}, [&](const MessageView&) { return ++n < 5; });
  EXPECT_TRUE(s.ok()) << s.to_string();
  EXPECT_EQ(n, std::min<size_t>(5, want.size()));

  // Attachments (data and CRC) and metadata.
  const YAML::Node& wa = c.manifest["expected"]["attachments"];
  ASSERT_EQ(r.attachments().size(), empty ? 0u : wa.size());
  EXPECT_EQ(info.attachment_count, r.attachments().size());
  for (size_t i = 0; i < r.attachments().size(); ++i) {
    const AttachmentInfo& a = r.attachments()[i];
    EXPECT_EQ(a.name, wa[i]["name"].as<std::string>());
    EXPECT_EQ(a.media_type, wa[i]["media_type"].as<std::string>());
    EXPECT_EQ(a.log_time_ns, wa[i]["log_time"].as<uint64_t>());
    EXPECT_EQ(a.create_time_ns, wa[i]["create_time"].as<uint64_t>());
    std::vector<uint8_t> data;
    s = r.read_attachment(a, data);
    ASSERT_TRUE(s.ok()) << s.to_string();
    EXPECT_EQ(data.size(), wa[i]["size"].as<size_t>());
    EXPECT_EQ(crc32(data.data(), data.size()), wa[i]["crc"].as<uint32_t>());
  }
  const YAML::Node& wm = c.manifest["expected"]["metadata"];
  ASSERT_EQ(r.metadata().size(), empty ? 0u : wm.size());
  EXPECT_EQ(info.metadata_count, r.metadata().size());
  for (size_t i = 0; i < r.metadata().size(); ++i) {
    EXPECT_EQ(r.metadata()[i].name, wm[i]["name"].as<std::string>());
    EXPECT_EQ(r.metadata()[i].metadata, (wm[i]["metadata"].as<std::map<std::string, std::string>>()));
  }
}

TEST(ReaderMatrix, EveryForeignLayoutReadsExactlyWhatWasWritten) {
  const Corpus& c = corpus();
  if (c.dir.empty()) GTEST_FAIL() << "MPAR_MCAP_READER_MATRIX is not set (ctest fixture mcap_reader_matrix)";
  ASSERT_EQ(c.messages.size(), 90u);
  std::map<std::string, int> outcomes;
  int indexed = 0;
  for (const auto& entry : c.manifest["files"]) {
    const std::string file = entry["file"].as<std::string>();
    const std::string expect = entry["expect"].as<std::string>();
    const std::string path = c.dir + "/" + file;
    SCOPED_TRACE(file);
    for (bool use_summary : {true, false}) {
      SCOPED_TRACE(use_summary ? "through the summary" : "linear scan");
      ReaderOptions o;
      o.use_summary = use_summary;
      McapReader r;
      const Status open = r.open(path, o);
      if (expect == "ok" || (expect == "read_error" && !use_summary)) {
        ASSERT_TRUE(open.ok()) << open.to_string();
        check_good_file(r, entry, use_summary);
        if (use_summary && r.indexed()) ++indexed;
      } else if (expect == "read_error") {
        // The summary is consistent but understates the file: only a whole read can tell.
        ASSERT_TRUE(open.ok()) << open.to_string();
        Got got;
        const Status s = read(r, {}, got, c.topics);
        ASSERT_FALSE(s.ok());
        EXPECT_EQ(s.code, ErrorCode::kMalformed) << s.to_string();
        EXPECT_NE(s.message.find("Statistics"), std::string::npos) << s.message;
      } else {
        ASSERT_EQ(expect, "error");
        Status s = open;
        if (s.ok()) {
          Got got;
          s = read(r, {}, got, c.topics);
          EXPECT_LT(got.messages.size(), c.messages.size());
        }
        ASSERT_FALSE(s.ok()) << "a damaged file read without an error";
        EXPECT_FALSE(s.message.empty());
      }
      if (HasFatalFailure()) return;
    }
    ++outcomes[expect];
  }
  // The corpus itself: 320 McapWriter option sets, 432 hand-placed layouts, 4 summaries with
  // gaps or lies, 3 truncations, 3 empty files (a generator change must not shrink it unnoticed).
  EXPECT_GE(outcomes["ok"], 750);
  EXPECT_GE(outcomes["error"], 3);
  EXPECT_EQ(outcomes["read_error"], 1);
  std::printf("reader matrix: %d good files (%d of them through a complete summary), %d damaged, %d understated\n",
              outcomes["ok"], indexed, outcomes["error"], outcomes["read_error"]);
}

}  // namespace
