// The two crtk_msgs types the dVRK's ROS bridge uses for an arm's state
// (crtk_msgs 1.1.0, carried in ros1_msgs/crtk_msgs/ with their
// provenance): crtk_msgs is not packaged for Debian, and a message is only
// its fields, its name, its MD5 sum and its text. roscpp matches a
// connection by DataType and MD5Sum, so both must be exactly the
// generated ones (tests/devices/dvrk_mtm/crtk_md5_check.py recomputes the
// sums with genmsg): a wrong sum passes every loopback test and fails on
// the first real console.
//
// Plain structs with roscpp's traits specialised, as gencpp writes them
// for the default allocator only (vfix never uses another). C++17 and
// ROS headers: only for the ROS translation units (ros_link.cpp,
// mtm_emulator_ros.cpp).
#pragma once

#include <ros/builtin_message_traits.h>
#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <std_msgs/Header.h>

#include <boost/shared_ptr.hpp>

#include <string>

namespace vfix::devio::crtk {

// crtk_msgs/StringStamped: /<arm>/state_command ("enable", "home", ...).
struct StringStamped {
  std_msgs::Header header;
  std::string string;
  typedef boost::shared_ptr<StringStamped> Ptr;
  typedef boost::shared_ptr<StringStamped const> ConstPtr;
};

// crtk_msgs/OperatingState: /<arm>/operating_state, published by the
// bridge on each change (an event), not periodically.
struct OperatingState {
  std_msgs::Header header;
  std::string state;  // "DISABLED", "ENABLED", "PAUSED", "FAULT"
  bool is_homed = false;
  bool is_busy = false;
  typedef boost::shared_ptr<OperatingState> Ptr;
  typedef boost::shared_ptr<OperatingState const> ConstPtr;
};

// A definition's text ends with those of the messages it uses: here
// std_msgs/Header's, as Debian's generated header gives it.
inline std::string with_header(const char* own) {
  return std::string(own) +
         "\n================================================================================\n"
         "MSG: std_msgs/Header\n" +
         ros::message_traits::Definition<std_msgs::Header>::value();
}

}  // namespace vfix::devio::crtk

namespace ros::message_traits {

template <> struct IsMessage<vfix::devio::crtk::StringStamped> : TrueType {};
template <> struct IsMessage<const vfix::devio::crtk::StringStamped> : TrueType {};
template <> struct HasHeader<vfix::devio::crtk::StringStamped> : TrueType {};
template <> struct HasHeader<const vfix::devio::crtk::StringStamped> : TrueType {};
template <> struct IsFixedSize<vfix::devio::crtk::StringStamped> : FalseType {};
template <> struct IsFixedSize<const vfix::devio::crtk::StringStamped> : FalseType {};

template <> struct MD5Sum<vfix::devio::crtk::StringStamped> {
  static const char* value() { return "5e3e46086181199270f1ac3a28a5977f"; }
  static const char* value(const vfix::devio::crtk::StringStamped&) { return value(); }
};
template <> struct DataType<vfix::devio::crtk::StringStamped> {
  static const char* value() { return "crtk_msgs/StringStamped"; }
  static const char* value(const vfix::devio::crtk::StringStamped&) { return value(); }
};
template <> struct Definition<vfix::devio::crtk::StringStamped> {
  static const char* value() {
    static const std::string text = vfix::devio::crtk::with_header("Header     header\nstring\t   string\n");
    return text.c_str();
  }
  static const char* value(const vfix::devio::crtk::StringStamped&) { return value(); }
};

template <> struct IsMessage<vfix::devio::crtk::OperatingState> : TrueType {};
template <> struct IsMessage<const vfix::devio::crtk::OperatingState> : TrueType {};
template <> struct HasHeader<vfix::devio::crtk::OperatingState> : TrueType {};
template <> struct HasHeader<const vfix::devio::crtk::OperatingState> : TrueType {};
template <> struct IsFixedSize<vfix::devio::crtk::OperatingState> : FalseType {};
template <> struct IsFixedSize<const vfix::devio::crtk::OperatingState> : FalseType {};

template <> struct MD5Sum<vfix::devio::crtk::OperatingState> {
  static const char* value() { return "b1bd4021639d9d9c5fbfff78d6ff3158"; }
  static const char* value(const vfix::devio::crtk::OperatingState&) { return value(); }
};
template <> struct DataType<vfix::devio::crtk::OperatingState> {
  static const char* value() { return "crtk_msgs/OperatingState"; }
  static const char* value(const vfix::devio::crtk::OperatingState&) { return value(); }
};
template <> struct Definition<vfix::devio::crtk::OperatingState> {
  static const char* value() {
    static const std::string text = vfix::devio::crtk::with_header(
        "#\n# See https://github.com/collaborative-robotics/documentation/wiki/Robot-API-status\n#\n"
        "# Standard states include DISABLED, ENABLED, PAUSED and FAULT\n#\n"
        "Header  header\nstring  state\nbool    is_homed\nbool    is_busy\n");
    return text.c_str();
  }
  static const char* value(const vfix::devio::crtk::OperatingState&) { return value(); }
};

}  // namespace ros::message_traits

namespace ros::serialization {

template <> struct Serializer<vfix::devio::crtk::StringStamped> {
  template <typename Stream, typename T> inline static void allInOne(Stream& stream, T m) {
    stream.next(m.header);
    stream.next(m.string);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

template <> struct Serializer<vfix::devio::crtk::OperatingState> {
  template <typename Stream, typename T> inline static void allInOne(Stream& stream, T m) {
    stream.next(m.header);
    stream.next(m.state);
    stream.next(m.is_homed);
    stream.next(m.is_busy);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

}  // namespace ros::serialization
