// TFMessage = TransformStamped[]: header, child_frame_id, Transform{Vector3 translation, Quaternion
// rotation}.
#include "msgs/tf_encode.h"

#include <cstring>
#include <string>

namespace pgff::loaders::msgs {

namespace {

class Out {
 public:
  explicit Out(bool cdr) : cdr_(cdr) {
    if (cdr_) bytes_ = {0x00, 0x01, 0x00, 0x00};  // CDR little-endian encapsulation
  }
  template <typename T>
  void Put(T value) {
    Align(sizeof(T));
    const std::size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &value, sizeof(T));
  }
  void PutString(const std::string& s) {
    Put(static_cast<std::uint32_t>(s.size() + (cdr_ ? 1 : 0)));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    if (cdr_) bytes_.push_back(0);
  }
  std::vector<std::uint8_t> Take() { return std::move(bytes_); }

 private:
  // CDR aligns each primitive to its size, counted from the end of the 4-byte encapsulation header.
  void Align(std::size_t n) {
    if (!cdr_) return;
    while ((bytes_.size() - 4) % n != 0) bytes_.push_back(0);
  }
  bool cdr_;
  std::vector<std::uint8_t> bytes_;
};

std::vector<std::uint8_t> Encode(const std::vector<StampedPose>& transforms, bool cdr) {
  Out out(cdr);
  out.Put(static_cast<std::uint32_t>(transforms.size()));
  for (const StampedPose& t : transforms) {
    if (!cdr) out.Put(t.header.seq);
    const TimeNs sec = t.header.stamp_ns / kNsPerSecond, nsec = t.header.stamp_ns % kNsPerSecond;
    if (cdr) {
      out.Put(static_cast<std::int32_t>(sec));
    } else {
      out.Put(static_cast<std::uint32_t>(sec));
    }
    out.Put(static_cast<std::uint32_t>(nsec));
    out.PutString(t.header.frame_id);
    out.PutString(t.child_frame_id);
    const Eigen::Vector3d p = t.pose.translation();
    const Eigen::Quaterniond q(t.pose.linear());
    for (double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}) out.Put(v);
  }
  return out.Take();
}

}  // namespace

std::vector<std::uint8_t> EncodeTfMessageRos1(const std::vector<StampedPose>& transforms) {
  return Encode(transforms, false);
}
std::vector<std::uint8_t> EncodeTfMessageCdr(const std::vector<StampedPose>& transforms) {
  return Encode(transforms, true);
}

const char* TfMessageDefinitionRos1() {
  return "geometry_msgs/TransformStamped[] transforms\n"
         "\n================================================================================\n"
         "MSG: geometry_msgs/TransformStamped\n"
         "Header header\nstring child_frame_id # the frame id of the child frame\nTransform transform\n"
         "\n================================================================================\n"
         "MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n"
         "\n================================================================================\n"
         "MSG: geometry_msgs/Transform\nVector3 translation\nQuaternion rotation\n"
         "\n================================================================================\n"
         "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
         "\n================================================================================\n"
         "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n";
}

const char* TfMessageDefinitionRos2() {
  return "geometry_msgs/TransformStamped[] transforms\n"
         "================================================================================\n"
         "MSG: geometry_msgs/TransformStamped\nstd_msgs/Header header\nstring child_frame_id\n"
         "Transform transform\n"
         "================================================================================\n"
         "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
         "================================================================================\n"
         "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
         "================================================================================\n"
         "MSG: geometry_msgs/Transform\nVector3 translation\nQuaternion rotation\n"
         "================================================================================\n"
         "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
         "================================================================================\n"
         "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n";
}

}  // namespace pgff::loaders::msgs
