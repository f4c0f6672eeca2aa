// The ROS 2 sqlite3 bag reader on the real nebula Velodyne bags in ../shared/data/bags/ros2_velodyne
// (VelodyneScan messages, values learned from the .db3 with python3's sqlite3) and on small bags built
// here that are broken in one way each.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>

#include "bag/ros2_sqlite_reader.h"
#include "msgs/cdr.h"
#include "msgs/cdr_stream.h"
#include "pgff/common/error.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr std::uint8_t kBlockFlagLow = 0xFF, kBlockFlagHigh = 0xEE;  // VLP data sheet: block flag 0xFFEE

struct ExpectedBag {
  const char* folder;
  const char* topic;
  const char* frame_id;
  std::vector<std::size_t> packets_per_scan;
  TimeNs first_log_ns, last_log_ns, duration_ns;  // metadata.yaml: starting_time, duration
  TimeNs first_header_ns, first_last_packet_ns;   // header stamp and last packet stamp of message 0
};

const ExpectedBag kVlp16{"bags/ros2_velodyne/nebula_velodyne_vlp16/1673400471837873222",
                         "/velodyne_packets",
                         "velodyne",
                         {151, 151, 151, 150},
                         1673400471837873222,
                         1673400472138016708,
                         300143486,
                         1673400471737763166,
                         1673400471837293386};
const ExpectedBag kVlp32{"bags/ros2_velodyne/nebula_velodyne_vlp32/1713492677464078412",
                         "/sensing/lidar/front/velodyne_packets",
                         "velodyne_front",
                         {76, 76, 76, 75, 76},
                         1713492677464078412,
                         1713492677841065510,
                         376987098,
                         1713492677327771785,
                         1713492677427229135};

void ExpectBagReadsAsRecorded(const fs::path& folder, const ExpectedBag& expected) {
  const auto reader = OpenRos2Sqlite(folder);
  EXPECT_EQ(reader->FormatName(), "ROS 2 bag (sqlite3)");
  ASSERT_EQ(reader->Topics().size(), 1u);
  const LogTopic& topic = reader->Topics()[0];
  EXPECT_EQ(topic.name, expected.topic);
  EXPECT_EQ(topic.type, "velodyne_msgs/msg/VelodyneScan");
  EXPECT_EQ(topic.serialization, Serialization::kCdr);
  ASSERT_TRUE(topic.message_count.has_value());
  EXPECT_EQ(*topic.message_count, expected.packets_per_scan.size());  // metadata.yaml

  std::vector<TimeNs> log_stamps;
  std::vector<std::size_t> packets_per_scan;
  while (auto message = reader->Next()) {
    EXPECT_EQ(message->index, log_stamps.size());
    const std::string what = fmt::format("message {}", message->index);
    const msgs::VelodyneScan scan = msgs::cdr::DecodeVelodyneScan(message->data, what);
    EXPECT_EQ(scan.header.frame_id, expected.frame_id);
    if (log_stamps.empty()) {
      EXPECT_EQ(scan.header.stamp_ns, expected.first_header_ns);
      EXPECT_EQ(scan.packets.front().stamp_ns, expected.first_header_ns);
      EXPECT_EQ(scan.packets.back().stamp_ns, expected.first_last_packet_ns);
    }
    // A scan's header stamp is that of its first packet and lies before the time it was logged.
    EXPECT_EQ(scan.header.stamp_ns, scan.packets.front().stamp_ns) << what;
    EXPECT_LT(scan.header.stamp_ns, message->log_stamp_ns) << what;
    for (std::size_t i = 0; i < scan.packets.size(); ++i) {
      const auto& data = scan.packets[i].data;
      ASSERT_EQ(data.size(), 1206u);
      EXPECT_EQ(data[0], kBlockFlagLow) << what << " packet " << i;
      EXPECT_EQ(data[1], kBlockFlagHigh) << what << " packet " << i;
      if (i > 0) {
        EXPECT_GE(scan.packets[i].stamp_ns, scan.packets[i - 1].stamp_ns) << what << " packet " << i;
      }
    }
    log_stamps.push_back(message->log_stamp_ns);
    packets_per_scan.push_back(scan.packets.size());
  }
  EXPECT_EQ(packets_per_scan, expected.packets_per_scan);  // counted == metadata.yaml's message_count
  ASSERT_FALSE(log_stamps.empty());
  EXPECT_TRUE(std::is_sorted(log_stamps.begin(), log_stamps.end()));
  EXPECT_EQ(log_stamps.front(), expected.first_log_ns);
  EXPECT_EQ(log_stamps.back(), expected.last_log_ns);
  EXPECT_EQ(log_stamps.back() - log_stamps.front(), expected.duration_ns);
}

TEST(Ros2SqliteRealBagTest, Vlp16BagHasFourScansOfVelodynePacketsWithBlockFlags) {
  PGFF_REQUIRE_SHARED_DATA(folder, kVlp16.folder);
  ExpectBagReadsAsRecorded(folder, kVlp16);
}

TEST(Ros2SqliteRealBagTest, Vlp32BagHasFiveScansOfVelodynePacketsWithBlockFlags) {
  PGFF_REQUIRE_SHARED_DATA(folder, kVlp32.folder);
  ExpectBagReadsAsRecorded(folder, kVlp32);
}

TEST(Ros2SqliteRealBagTest, BareDb3FileCountsMessagesWithAQuery) {
  PGFF_REQUIRE_SHARED_DATA(folder, kVlp32.folder);
  const auto reader = OpenRos2Sqlite(folder / "1713492677464078412_0.db3");
  ASSERT_EQ(reader->Topics().size(), 1u);
  EXPECT_EQ(reader->Topics()[0].message_count, 5u);
  std::size_t count = 0;
  while (reader->Next()) ++count;
  EXPECT_EQ(count, 5u);
}

// --- small bags built here ---

class Db3Builder {
 public:
  explicit Db3Builder(const fs::path& path) {
    EXPECT_EQ(sqlite3_open(path.string().c_str(), &db_), SQLITE_OK);
  }
  ~Db3Builder() { sqlite3_close(db_); }
  void Exec(const std::string& sql) {
    char* error = nullptr;
    EXPECT_EQ(sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK) << (error ? error : "");
    sqlite3_free(error);
  }
  void Tables() {
    Exec(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
        "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)");
    Exec(
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT "
        "NULL, "
        "data BLOB NOT NULL)");
  }
  // A std_msgs/String message "text" (CDR little-endian) as an SQL blob literal.
  static std::string StringBlob(const std::string& text) {
    const std::vector<std::uint8_t> bytes = Cdr(text);
    std::string hex = "X'";
    for (const std::uint8_t b : bytes) hex += fmt::format("{:02X}", b);
    return hex + "'";
  }
  static std::vector<std::uint8_t> Cdr(const std::string& text) {
    msgs::cdr::CdrWriter writer;
    writer.WriteString(text);
    return writer.Finish();
  }

 private:
  sqlite3* db_ = nullptr;
};

void WriteStringBag(const fs::path& path, const std::string& topic,
                    std::vector<std::pair<TimeNs, std::string>> rows) {
  Db3Builder db(path);
  db.Tables();
  db.Exec(fmt::format("INSERT INTO topics VALUES (1, '{}', 'std_msgs/msg/String', 'cdr', '')", topic));
  for (const auto& [stamp, text] : rows)
    db.Exec(fmt::format("INSERT INTO messages (topic_id, timestamp, data) VALUES (1, {}, {})", stamp,
                        Db3Builder::StringBlob(text)));
}

TEST(Ros2SqliteReaderTest, SplitBagIsReadInTheOrderMetadataListsItsFilesAndByTimestampInEach) {
  const fs::path folder = test::MakeTempDir("ros2_split_bag");
  WriteStringBag(folder / "bag_1.db3", "/chatter", {{300, "c"}, {200, "b"}});
  WriteStringBag(folder / "bag_0.db3", "/chatter", {{100, "a"}, {50, "z"}});
  std::ofstream(folder / "metadata.yaml")
      << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n  relative_file_paths:\n"
         "    - bag_0.db3\n    - bag_1.db3\n  topics_with_message_count:\n    - topic_metadata:\n"
         "        name: /chatter\n        type: std_msgs/msg/String\n        serialization_format: cdr\n"
         "      message_count: 4\n  compression_format: \"\"\n";
  const auto reader = OpenRos2Sqlite(folder);
  ASSERT_EQ(reader->Topics().size(), 1u);
  EXPECT_EQ(reader->Topics()[0].message_count, 4u);
  std::vector<std::pair<TimeNs, std::string>> read;
  while (auto message = reader->Next())
    read.emplace_back(message->log_stamp_ns, msgs::cdr::DecodeString(message->data, "test").data);
  const std::vector<std::pair<TimeNs, std::string>> expected = {
      {50, "z"}, {100, "a"}, {200, "b"}, {300, "c"}};
  EXPECT_EQ(read, expected);
}

TEST(Ros2SqliteReaderTest, SerializationOtherThanCdrIsAnInputErrorNamingFileAndTopic) {
  const fs::path path = test::MakeTempDir("ros2_ros1_format") / "bag.db3";
  {
    Db3Builder db(path);
    db.Tables();
    db.Exec("INSERT INTO topics VALUES (1, '/odom', 'nav_msgs/msg/Odometry', 'ros1', '')");
  }
  try {
    OpenRos2Sqlite(path);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path.string()));
    EXPECT_THAT(error.what(), HasSubstr("/odom"));
    EXPECT_THAT(error.what(), HasSubstr("\"ros1\""));
  }
}

TEST(Ros2SqliteReaderTest, MissingMessagesTableIsAnInputError) {
  const fs::path path = test::MakeTempDir("ros2_no_messages") / "bag.db3";
  {
    Db3Builder db(path);
    db.Exec(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT, type TEXT, serialization_format TEXT, "
        "offered_qos_profiles TEXT)");
  }
  try {
    OpenRos2Sqlite(path);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("no table \"messages\""));
  }
}

TEST(Ros2SqliteReaderTest, MessageWithUnknownTopicIdIsAnInputErrorNamingTheMessageId) {
  const fs::path path = test::MakeTempDir("ros2_unknown_topic") / "bag.db3";
  {
    Db3Builder db(path);
    db.Tables();
    db.Exec("INSERT INTO topics VALUES (1, '/chatter', 'std_msgs/msg/String', 'cdr', '')");
    db.Exec(fmt::format("INSERT INTO messages VALUES (1, 1, 10, {})", Db3Builder::StringBlob("ok")));
    db.Exec(fmt::format("INSERT INTO messages VALUES (7, 99, 20, {})", Db3Builder::StringBlob("lost")));
  }
  const auto reader = OpenRos2Sqlite(path);
  const auto first = reader->Next();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->data, Db3Builder::Cdr("ok"));
  try {
    reader->Next();
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path.string()));
    EXPECT_THAT(error.what(), HasSubstr("message id 7"));
    EXPECT_THAT(error.what(), HasSubstr("topic_id 99"));
  }
}

TEST(Ros2SqliteReaderTest, CorruptDatabaseIsAnInputErrorNamingTheFile) {
  const fs::path path = test::MakeTempDir("ros2_corrupt") / "bag.db3";
  std::ofstream(path, std::ios::binary) << std::string(4096, 'x');
  try {
    OpenRos2Sqlite(path);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path.string()));
  }
}

TEST(Ros2SqliteReaderTest, McapStorageInMetadataIsRejectedWithAHint) {
  const fs::path folder = test::MakeTempDir("ros2_mcap_storage");
  std::ofstream(folder / "metadata.yaml")
      << "rosbag2_bagfile_information:\n  storage_identifier: mcap\n  relative_file_paths:\n    - a.mcap\n";
  EXPECT_THROW(OpenRos2Sqlite(folder), InputError);
}

}  // namespace
}  // namespace pgff::loaders
