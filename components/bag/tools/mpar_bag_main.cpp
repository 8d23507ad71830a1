// SPDX-License-Identifier: Apache-2.0
// mpar_bag: record, play, inspect and recover MCAP bags (rosbag2 layout), like `ros2 bag`.
// record and play run the recorder / player component in this process; info and recover use
// the bag library directly.
#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <mpar/bag/reader.hpp>
#include <mpar/bag/recover.hpp>
#include <mpar/runtime/component_runner.hpp>

namespace {

const char* kUsage =
    "usage:\n"
    "  mpar_bag record [-o FILE] (-a | TOPIC...) [--compression none|zstd|lz4] [--compression-level L]\n"
    "                  [--duration S] [--max-messages N] [--chunk-size BYTES] [--use-sim-time] [--ros-args ...]\n"
    "                  (zstd level -7..19, default -3: keeps up with camera + depth at 30 Hz on 2 cores)\n"
    "  mpar_bag play FILE [--rate R] [--loop] [--start-offset S] [--topics TOPIC...] [--remap FROM:=TO]...\n"
    "                [--clock] [--wait-for-subscribers TOPIC...] [--ros-args ...]\n"
    "  mpar_bag info FILE\n"
    "  mpar_bag recover FILE [-o OUT]   (OUT defaults to FILE with .recovered.mcap)\n";

int usage_error(const std::string& why) {
  std::fprintf(stderr, "mpar_bag: %s\n%s", why.c_str(), kUsage);
  return 2;
}

std::string yaml_list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", \"" : "\"") + items[i] + "\"";
  return out + "]";
}

// Splits argv at --ros-args: what follows goes to the component's NodeOptions.
struct Args {
  std::vector<std::string> own;
  std::vector<const char*> ros;
};

Args split(int argc, char** argv, int first) {
  Args a;
  a.ros.push_back(argv[0]);
  bool ros = false;
  for (int i = first; i < argc; ++i) {
    if (std::strcmp(argv[i], "--ros-args") == 0) ros = true;
    if (ros) {
      a.ros.push_back(argv[i]);
    } else {
      a.own.emplace_back(argv[i]);
    }
  }
  return a;
}

int run(const std::string& plugin, const std::string& node, const Args& args,
        std::vector<std::pair<std::string, std::string>> params, std::map<std::string, std::string> remaps = {}) {
  mpar::rt::ComponentSpec spec;
  spec.plugin = plugin;
  spec.options = mpar::rt::NodeOptions::from_arguments(static_cast<int>(args.ros.size()), args.ros.data(), node);
  for (auto& p : params) spec.options.parameter_overrides.insert(spec.options.parameter_overrides.begin(), p);
  for (auto& [from, to] : remaps) spec.options.remaps.emplace(from, to);
  return mpar::rt::run_components({spec}, 2, "mpar_bag");
}

bool is_flag(const std::string& s) { return s.size() > 1 && s[0] == '-'; }

int record(const Args& args) {
  std::vector<std::pair<std::string, std::string>> params;
  std::vector<std::string> topics;
  bool all = false;
  const auto& a = args.own;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto value = [&](const char* what) -> std::string {
      if (i + 1 >= a.size()) throw std::invalid_argument(std::string(what) + " needs a value");
      return a[++i];
    };
    if (a[i] == "-o" || a[i] == "--output")
      params.emplace_back("output", "\"" + value("-o") + "\"");
    else if (a[i] == "-a" || a[i] == "--all")
      all = true;
    else if (a[i] == "--compression")
      params.emplace_back("compression", value("--compression"));
    else if (a[i] == "--compression-level")
      params.emplace_back("compression_level", value("--compression-level"));
    else if (a[i] == "--duration")
      params.emplace_back("max_duration_s", value("--duration"));
    else if (a[i] == "--max-messages")
      params.emplace_back("max_messages", value("--max-messages"));
    else if (a[i] == "--chunk-size")
      params.emplace_back("chunk_size_bytes", value("--chunk-size"));
    else if (a[i] == "--use-sim-time")
      params.emplace_back("use_sim_time", "true");
    else if (is_flag(a[i]))
      throw std::invalid_argument("record: unknown option '" + a[i] + "'");
    else
      topics.push_back(a[i]);
  }
  if (!all && topics.empty()) throw std::invalid_argument("record: give topics or -a");
  if (all && !topics.empty()) throw std::invalid_argument("record: -a and a topic list exclude each other");
  params.emplace_back("all", all ? "true" : "false");
  if (!topics.empty()) params.emplace_back("topics", yaml_list(topics));
  return run("mpar::bag::RecorderComponent", "mpar_bag_recorder", args, params);
}

int play(const Args& args) {
  std::vector<std::pair<std::string, std::string>> params;
  std::map<std::string, std::string> remaps;
  std::vector<std::string> topics, wait;
  std::vector<std::string>* list = nullptr;  // the option whose values follow
  std::string file;
  const auto& a = args.own;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto value = [&](const char* what) -> std::string {
      if (i + 1 >= a.size()) throw std::invalid_argument(std::string(what) + " needs a value");
      return a[++i];
    };
    if (!is_flag(a[i])) {
      if (list)
        list->push_back(a[i]);
      else if (file.empty())
        file = a[i];
      else
        throw std::invalid_argument("play: one bag at a time ('" + a[i] + "')");
      continue;
    }
    list = nullptr;
    if (a[i] == "--rate" || a[i] == "-r")
      params.emplace_back("rate", value("--rate"));
    else if (a[i] == "--loop" || a[i] == "-l")
      params.emplace_back("loop", "true");
    else if (a[i] == "--start-offset")
      params.emplace_back("start_offset_s", value("--start-offset"));
    else if (a[i] == "--clock")
      params.emplace_back("publish_clock", "true");
    else if (a[i] == "--topics")
      list = &topics;
    else if (a[i] == "--wait-for-subscribers")
      list = &wait;
    else if (a[i] == "--remap" || a[i] == "-m") {
      const std::string r = value("--remap");
      const auto sep = r.find(":=");
      if (sep == std::string::npos || sep == 0 || sep + 2 >= r.size()) {
        throw std::invalid_argument("play: --remap takes FROM:=TO, not '" + r + "'");
      }
      remaps[r.substr(0, sep)] = r.substr(sep + 2);
    } else {
      throw std::invalid_argument("play: unknown option '" + a[i] + "'");
    }
  }
  if (file.empty()) throw std::invalid_argument("play: which bag?");
  params.emplace_back("bag", "\"" + file + "\"");
  if (!topics.empty()) params.emplace_back("topics", yaml_list(topics));
  if (!wait.empty()) params.emplace_back("wait_for_subscribers", yaml_list(wait));
  return run("mpar::bag::PlayerComponent", "mpar_bag_player", args, params, remaps);
}

int info(const Args& args) {
  if (args.own.size() != 1) throw std::invalid_argument("info: give one bag");
  mpar::bag::McapReader reader;
  const auto s = reader.open(args.own[0]);
  if (!s.ok()) {
    std::fprintf(stderr, "mpar_bag info: %s: %s\n", args.own[0].c_str(), s.to_string().c_str());
    return 1;
  }
  std::fputs(mpar::bag::format_info(reader.info()).c_str(), stdout);
  if (!reader.indexed()) {
    std::printf("(no usable summary: %s; read by a linear scan)\n", reader.summary_status().to_string().c_str());
  }
  return 0;
}

int recover(const Args& args) {
  std::string in, out;
  const auto& a = args.own;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == "-o" && i + 1 < a.size())
      out = a[++i];
    else if (is_flag(a[i]))
      throw std::invalid_argument("recover: unknown option '" + a[i] + "'");
    else if (in.empty())
      in = a[i];
    else
      throw std::invalid_argument("recover: one file at a time");
  }
  if (in.empty()) throw std::invalid_argument("recover: which file?");
  if (out.empty())
    out = (in.size() > 5 && in.substr(in.size() - 5) == ".mcap" ? in.substr(0, in.size() - 5) : in) + ".recovered.mcap";
  struct stat st {};
  const double mb = stat(in.c_str(), &st) == 0 ? static_cast<double>(st.st_size) / 1048576.0 : 0.0;
  std::fprintf(stderr, "recovering %s (%.1f MiB) into %s...\n", in.c_str(), mb, out.c_str());
  const auto r = mpar::bag::recover(in, out);
  if (!r.ok()) {
    std::fprintf(stderr, "mpar_bag recover: %s: %s\n", in.c_str(), r.status.to_string().c_str());
    return 1;
  }
  const auto& rep = r.value;
  std::printf("recovered %s -> %s\n  chunks kept %llu, discarded %llu\n  messages %llu, schemas %llu, channels %llu\n",
              in.c_str(), out.c_str(), static_cast<unsigned long long>(rep.chunks_kept),
              static_cast<unsigned long long>(rep.chunks_discarded), static_cast<unsigned long long>(rep.messages_kept),
              static_cast<unsigned long long>(rep.schemas_kept), static_cast<unsigned long long>(rep.channels_kept));
  if (rep.tail_bytes_discarded > 0) {
    std::printf("  discarded the last %llu bytes from offset %llu: %s\n",
                static_cast<unsigned long long>(rep.tail_bytes_discarded),
                static_cast<unsigned long long>(rep.valid_until_offset), rep.tail_reason.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage_error("which command?");
  const std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  try {
    const Args args = split(argc, argv, 2);
    if (cmd == "record") return record(args);
    if (cmd == "play") return play(args);
    if (cmd == "info") return info(args);
    if (cmd == "recover") return recover(args);
    return usage_error("unknown command '" + cmd + "'");
  } catch (const std::invalid_argument& e) {
    return usage_error(e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpar_bag %s: %s\n", cmd.c_str(), e.what());
    return 1;
  }
}
