#include "bag/ros2_sqlite_reader.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <unordered_map>

#include "bag/sqlite_db.h"
#include "pgff/common/error.h"

namespace pgff::loaders {
namespace {

namespace fs = std::filesystem;

// What pgff needs of rosbag2's metadata.yaml (rosbag2_storage/yaml.hpp, versions 1 to 9).
struct BagMetadata {
  std::vector<fs::path> files;
  std::map<std::string, std::size_t> message_counts;  // by topic name
};

BagMetadata ReadMetadata(const fs::path& folder) {
  const fs::path yaml_path = folder / "metadata.yaml";
  BagMetadata metadata;
  try {
    const YAML::Node info = YAML::LoadFile(yaml_path.string())["rosbag2_bagfile_information"];
    if (!info) throw InputError(fmt::format("{}: no rosbag2_bagfile_information", yaml_path.string()));
    const std::string storage = info["storage_identifier"].as<std::string>("sqlite3");
    if (storage != "sqlite3")
      throw InputError(
          fmt::format("{}: storage_identifier is \"{}\", this reader reads sqlite3 bags (open the "
                      ".mcap file itself for an MCAP bag)",
                      yaml_path.string(), storage));
    const std::string compression = info["compression_format"].as<std::string>("");
    if (!compression.empty())
      throw InputError(
          fmt::format("{}: compressed bags (compression_format \"{}\") are not supported; "
                      "decompress it with `ros2 bag convert` first",
                      yaml_path.string(), compression));
    for (const YAML::Node& file : info["relative_file_paths"]) {
      const fs::path relative = file.as<std::string>();
      // Old rosbag2 versions listed paths with the bag folder's name in front.
      metadata.files.push_back(fs::exists(folder / relative) ? folder / relative
                                                             : folder / relative.filename());
    }
    for (const YAML::Node& topic : info["topics_with_message_count"])
      metadata.message_counts[topic["topic_metadata"]["name"].as<std::string>()] =
          topic["message_count"].as<std::size_t>();
  } catch (const YAML::Exception& error) {
    throw InputError(fmt::format("{}: not a rosbag2 metadata file: {}", yaml_path.string(), error.what()));
  }
  if (metadata.files.empty())
    throw InputError(fmt::format("{}: relative_file_paths lists no .db3 file", yaml_path.string()));
  return metadata;
}

std::vector<fs::path> Db3FilesIn(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().extension() == ".db3") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw InputError(fmt::format("{}: holds neither metadata.yaml nor .db3 files", folder.string()));
  return files;
}

void RequireTables(const sqlite::Database& db) {
  for (const char* table : {"topics", "messages"}) {
    sqlite::Statement query(
        db, fmt::format("SELECT 1 FROM sqlite_master WHERE type='table' AND name='{}'", table));
    if (!query.Step())
      throw InputError(fmt::format("{}: has no table \"{}\" (not a ROS 2 bag)", db.Path().string(), table));
  }
}

class Ros2SqliteReader final : public LogReader {
 public:
  explicit Ros2SqliteReader(const fs::path& path);

  const fs::path& Path() const override { return path_; }
  std::string FormatName() const override { return "ROS 2 bag (sqlite3)"; }
  const std::vector<LogTopic>& Topics() const override { return topics_; }
  void SelectTopics(const std::vector<std::size_t>& topics) override;
  std::optional<LogMessage> Next() override;
  std::vector<std::string> Warnings() const override { return warnings_; }

 private:
  // Per .db3: its topics table's ids -> indexes into topics_ (topics are matched across files by name).
  struct DbFile {
    fs::path path;
    std::unordered_map<std::int64_t, std::size_t> topic_of_id;
  };
  void ReadTopics(DbFile& file, std::map<std::string, std::size_t>& counted);
  bool OpenNextFile();

  fs::path path_;
  std::vector<DbFile> files_;
  std::vector<LogTopic> topics_;
  std::vector<bool> selected_;
  std::vector<std::string> warnings_;
  std::size_t next_file_ = 0;
  std::unique_ptr<sqlite::Database> db_;
  std::unique_ptr<sqlite::Statement> messages_;
  std::size_t next_index_ = 0;
};

Ros2SqliteReader::Ros2SqliteReader(const fs::path& path) : path_(path) {
  std::optional<BagMetadata> metadata;
  std::vector<fs::path> paths;
  if (fs::is_directory(path) && fs::exists(path / "metadata.yaml")) {
    metadata = ReadMetadata(path);
    paths = metadata->files;
  } else if (fs::is_directory(path)) {
    paths = Db3FilesIn(path);
    warnings_.push_back(
        fmt::format("{}: no metadata.yaml; read the .db3 files in name order", path.string()));
  } else {
    paths = {path};
  }
  std::map<std::string, std::size_t> counted;
  for (const fs::path& file : paths) {
    files_.push_back(DbFile{file, {}});
    ReadTopics(files_.back(), counted);
  }
  for (LogTopic& topic : topics_) {
    const bool from_metadata = metadata && metadata->message_counts.count(topic.name);
    topic.message_count = from_metadata ? metadata->message_counts.at(topic.name) : counted[topic.name];
  }
  selected_.assign(topics_.size(), true);
}

void Ros2SqliteReader::ReadTopics(DbFile& file, std::map<std::string, std::size_t>& counted) {
  const sqlite::Database db(file.path);
  RequireTables(db);
  sqlite::Statement query(db, "SELECT id, name, type, serialization_format FROM topics ORDER BY id");
  while (query.Step()) {
    const std::string name = query.Text(1), type = query.Text(2), format = query.Text(3);
    if (format != "cdr")
      throw InputError(fmt::format("{}: topic {} ({}) has serialization format \"{}\", expected \"cdr\"",
                                   file.path.string(), query.Int(0), name, format));
    auto known =
        std::find_if(topics_.begin(), topics_.end(), [&](const LogTopic& t) { return t.name == name; });
    if (known == topics_.end()) {
      topics_.push_back(LogTopic{name, type, "", "", Serialization::kCdr, std::nullopt});
      known = topics_.end() - 1;
    } else if (known->type != type) {
      throw InputError(fmt::format("{}: topic {} has type {} here but {} in an earlier file",
                                   file.path.string(), name, type, known->type));
    }
    file.topic_of_id[query.Int(0)] = static_cast<std::size_t>(known - topics_.begin());
  }
  sqlite::Statement count(db, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id");
  while (count.Step()) {
    const auto topic = file.topic_of_id.find(count.Int(0));
    if (topic != file.topic_of_id.end()) counted[topics_[topic->second].name] += count.Int(1);
  }
}

void Ros2SqliteReader::SelectTopics(const std::vector<std::size_t>& topics) {
  selected_.assign(topics_.size(), false);
  for (const std::size_t topic : topics) {
    PGFF_CHECK(topic < topics_.size(), "topic {} of {}", topic, topics_.size());
    selected_[topic] = true;
  }
}

bool Ros2SqliteReader::OpenNextFile() {
  messages_.reset();
  db_.reset();
  if (next_file_ == files_.size()) return false;
  db_ = std::make_unique<sqlite::Database>(files_[next_file_++].path);
  messages_ = std::make_unique<sqlite::Statement>(
      *db_, "SELECT id, topic_id, timestamp, data FROM messages ORDER BY timestamp, id");
  return true;
}

std::optional<LogMessage> Ros2SqliteReader::Next() {
  while (messages_ || OpenNextFile()) {
    if (!messages_->Step()) {
      messages_.reset();
      continue;
    }
    const DbFile& file = files_[next_file_ - 1];
    const std::int64_t id = messages_->Int(0), topic_id = messages_->Int(1);
    const auto topic = file.topic_of_id.find(topic_id);
    if (topic == file.topic_of_id.end())
      throw InputError(fmt::format("{}: message id {} has topic_id {}, which the topics table does not list",
                                   file.path.string(), id, topic_id));
    if (!selected_[topic->second]) continue;
    const ByteSpan data = messages_->Blob(3);
    LogMessage message;
    message.topic = topic->second;
    message.log_stamp_ns = messages_->Int(2);
    message.data.assign(data.begin(), data.end());
    message.index = next_index_++;
    return message;
  }
  return std::nullopt;
}

}  // namespace

std::unique_ptr<LogReader> OpenRos2Sqlite(const std::filesystem::path& path) {
  return std::make_unique<Ros2SqliteReader>(path);
}

}  // namespace pgff::loaders
