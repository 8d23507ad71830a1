// SPDX-License-Identifier: Apache-2.0
// Golden CDR bytes worked out by hand from the OMG CDR rules (little endian, XCDR1 as ROS 2
// uses): a 4-byte encapsulation header {0x00, 0x01, 0x00, 0x00}, then every primitive aligned
// to its own size counted from the end of that header, strings as uint32 length (with the NUL)
// followed by the characters and a NUL, sequences as uint32 count followed by the elements.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/std_msgs/Header.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>

namespace {

template <class T>
std::vector<std::uint8_t> serialize(T& msg) {
  typename mpar::rt::TypeSupport<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  EXPECT_TRUE(type.serialize(&msg, &payload));
  return {payload.data, payload.data + payload.length};
}

template <class T>
T deserialize(std::vector<std::uint8_t> bytes) {
  typename mpar::rt::TypeSupport<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  T out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

const std::vector<std::uint8_t> kEncapsulation{0x00, 0x01, 0x00, 0x00};

std::vector<std::uint8_t> cat(std::initializer_list<std::vector<std::uint8_t>> parts) {
  std::vector<std::uint8_t> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

}  // namespace

TEST(CdrGolden, Header) {
  std_msgs::msg::Header h;
  h.stamp().sec(1);
  h.stamp().nanosec(2);
  h.frame_id("cam");
  const auto expected = cat({kEncapsulation,
                             {0x01, 0x00, 0x00, 0x00},                         // stamp.sec
                             {0x02, 0x00, 0x00, 0x00},                         // stamp.nanosec
                             {0x04, 0x00, 0x00, 0x00, 'c', 'a', 'm', 0x00}});  // frame_id
  EXPECT_EQ(serialize(h), expected);
  EXPECT_EQ(deserialize<std_msgs::msg::Header>(expected).frame_id(), "cam");
}

TEST(CdrGolden, SmallImage) {
  sensor_msgs::msg::Image img;
  img.header().stamp().sec(10);
  img.header().stamp().nanosec(20);
  img.header().frame_id("cam");
  img.height(2);
  img.width(3);
  img.encoding("mono8");
  img.is_bigendian(0);
  img.step(3);
  img.data({1, 2, 3, 4, 5, 6});
  const auto expected = cat({kEncapsulation,
                             {0x0a, 0, 0, 0, 0x14, 0, 0, 0},               // offsets 0..7: stamp
                             {0x04, 0, 0, 0, 'c', 'a', 'm', 0},            // 8..15: frame_id
                             {0x02, 0, 0, 0},                              // 16: height
                             {0x03, 0, 0, 0},                              // 20: width
                             {0x06, 0, 0, 0, 'm', 'o', 'n', 'o', '8', 0},  // 24..33: encoding
                             {0x00},                                       // 34: is_bigendian
                             {0x00},                                       // 35: pad to 4
                             {0x03, 0, 0, 0},                              // 36: step
                             {0x06, 0, 0, 0, 1, 2, 3, 4, 5, 6}});          // 40: data
  EXPECT_EQ(serialize(img), expected);
  const auto back = deserialize<sensor_msgs::msg::Image>(expected);
  EXPECT_EQ(back.encoding(), "mono8");
  EXPECT_EQ(back.data().size(), 6u);
}

TEST(CdrGolden, TfMessage) {
  tf2_msgs::msg::TFMessage tf;
  geometry_msgs::msg::TransformStamped t;
  t.header().stamp().sec(1);
  t.header().frame_id("world");
  t.child_frame_id("camera");
  t.transform().translation().x(1.0);
  t.transform().translation().y(2.0);
  t.transform().translation().z(3.0);
  t.transform().rotation().w(1.0);
  tf.transforms().push_back(t);
  const std::vector<std::uint8_t> zero8(8, 0);
  const auto expected = cat({kEncapsulation,
                             {0x01, 0, 0, 0},                                   // 0: transforms count
                             {0x01, 0, 0, 0, 0, 0, 0, 0},                       // 4: stamp
                             {0x06, 0, 0, 0, 'w', 'o', 'r', 'l', 'd', 0},       // 12..21: frame_id
                             {0x00, 0x00},                                      // 22: pad to 4
                             {0x07, 0, 0, 0, 'c', 'a', 'm', 'e', 'r', 'a', 0},  // 24..34: child_frame_id
                             {0, 0, 0, 0, 0},                                   // 35: pad to 8
                             {0, 0, 0, 0, 0, 0, 0xf0, 0x3f},                    // 40: x = 1.0
                             {0, 0, 0, 0, 0, 0, 0x00, 0x40},                    // 48: y = 2.0
                             {0, 0, 0, 0, 0, 0, 0x08, 0x40},                    // 56: z = 3.0
                             zero8,
                             zero8,
                             zero8,                             // 64..87: qx qy qz
                             {0, 0, 0, 0, 0, 0, 0xf0, 0x3f}});  // 88: qw = 1.0
  EXPECT_EQ(serialize(tf), expected);
  const auto back = deserialize<tf2_msgs::msg::TFMessage>(expected);
  ASSERT_EQ(back.transforms().size(), 1u);
  EXPECT_EQ(back.transforms()[0].child_frame_id(), "camera");
  EXPECT_DOUBLE_EQ(back.transforms()[0].transform().translation().z(), 3.0);
}
