#include "devio/streamer_json.hpp"

#include <vfix/abi.h>

#include <cmath>
#include <cstring>

namespace vfix::devio {

namespace {

// Typed access to a parsed document; every failure records the field.
class Reader {
 public:
  Reader(const JsonDoc& doc, ParseError& error) noexcept : d_(doc), e_(error) {}

  bool fail(Reject r, const char* why, std::string_view field) noexcept {
    e_.set(r, why, field);
    return false;
  }

  // Calls f(key_index, value_index) for each member of the object at `obj`;
  // stops at the first false.
  template <class F>
  bool members(std::size_t obj, F&& f) noexcept {
    std::size_t k = obj + 1;
    for (uint16_t m = 0; m < d_[obj].count; ++m) {
      const std::size_t v = k + 1;
      if (!f(k, v)) return false;
      k = d_[v].next;
    }
    return true;
  }

  bool object(std::size_t i, std::string_view field) noexcept {
    if (d_[i].type == JsonType::kObject) return true;
    return fail(Reject::kMalformed, "an object", field);
  }

  bool number(std::size_t i, double& out, std::string_view field) noexcept {
    const JsonToken& t = d_[i];
    // jsoncpp writes a NaN as null (and infinity as 1e+9999): a value the
    // arm produced but vfix cannot use, not bad JSON.
    if (t.type == JsonType::kNull) return fail(Reject::kValue, "a finite number (null: NaN)", field);
    if (t.type != JsonType::kNumber) return fail(Reject::kMalformed, "a number", field);
    if (!d_.number(t, out)) return fail(Reject::kValue, "a finite number", field);
    return true;
  }

  bool boolean(std::size_t i, bool& out, std::string_view field) noexcept {
    const JsonType t = d_[i].type;
    if (t != JsonType::kTrue && t != JsonType::kFalse) return fail(Reject::kMalformed, "true or false", field);
    out = t == JsonType::kTrue;
    return true;
  }

  bool string(std::size_t i, std::string_view& out, std::string_view field) noexcept {
    if (d_[i].type != JsonType::kString) return fail(Reject::kMalformed, "a string", field);
    out = d_.text(d_[i]);
    return true;
  }

  bool array(std::size_t i, uint16_t n, std::string_view field) noexcept {
    if (d_[i].type != JsonType::kArray || d_[i].count != n)
      return fail(Reject::kMalformed, n == 3 ? "an array of 3" : "an array of 6", field);
    return true;
  }

  // An array of n numbers into out[0..n).
  bool vector(std::size_t i, double* out, uint16_t n, std::string_view field) noexcept {
    if (!array(i, n, field)) return false;
    std::size_t k = i + 1;
    for (uint16_t c = 0; c < n; ++c) {
      if (!number(k, out[c], field)) return false;
      k = d_[k].next;
    }
    return true;
  }

  // [[r00,r01,r02],[r10,..],[r20,..]]: rows.
  bool matrix(std::size_t i, double* out, std::string_view field) noexcept {
    if (d_[i].type != JsonType::kArray || d_[i].count != 3)
      return fail(Reject::kMalformed, "3 rows of 3 numbers", field);
    std::size_t k = i + 1;
    for (int r = 0; r < 3; ++r) {
      if (d_[k].type != JsonType::kArray || d_[k].count != 3)
        return fail(Reject::kMalformed, "3 rows of 3 numbers", field);
      if (!vector(k, out + 3 * r, 3, field)) return false;
      k = d_[k].next;
    }
    return true;
  }

  bool rotation(std::size_t i, double* out, std::string_view field) noexcept {
    if (!matrix(i, out, field)) return false;
    const auto R = as_mat3(out);
    const double err = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
    if (!(err <= kRotationTolerance) || !(R.determinant() > 0.0))
      return fail(Reject::kValue, "a rotation matrix (orthonormal, det +1)", field);
    return true;
  }

  bool bounded(const double* a, int n, double limit, std::string_view field) noexcept {
    for (int c = 0; c < n; ++c)
      if (!(std::fabs(a[c]) <= limit)) return fail(Reject::kValue, "a value within the workspace", field);
    return true;
  }

  const JsonDoc& doc() const noexcept { return d_; }

 private:
  const JsonDoc& d_;
  ParseError& e_;
};

// Duplicate keys: jsoncpp keeps the last, silently; vfix refuses them.
bool first_time(Reader& r, uint32_t& seen, uint32_t bit, std::string_view key) noexcept {
  if ((seen & bit) != 0) return r.fail(Reject::kMalformed, "each key once", key);
  seen |= bit;
  return true;
}

// The mtsGenericObject fields every payload carries; true when `key` was one.
bool generic_field(Reader& r, std::size_t k, std::size_t v, bool& valid, double& timestamp,
                   bool& ok, bool* has_timestamp = nullptr) noexcept {
  const JsonDoc& d = r.doc();
  if (d.is(d[k], "Valid")) {
    ok = r.boolean(v, valid, "Valid");
    return true;
  }
  if (d.is(d[k], "AutomaticTimestamp")) {
    bool ignored = false;
    ok = r.boolean(v, ignored, "AutomaticTimestamp");
    return true;
  }
  if (d.is(d[k], "Timestamp")) {
    ok = r.number(v, timestamp, "Timestamp");
    if (has_timestamp != nullptr) *has_timestamp = ok;
    return true;
  }
  return false;
}

bool parse_pose(Reader& r, std::size_t obj, PoseMessage& out) noexcept {
  const JsonDoc& d = r.doc();
  if (!r.object(obj, "measured_cp")) return false;
  uint32_t seen = 0;
  out.valid = true;  // a payload without the flag is taken at its word
  const bool ok = r.members(obj, [&](std::size_t k, std::size_t v) {
    bool fine = true;
    if (generic_field(r, k, v, out.valid, out.timestamp, fine, &out.has_timestamp)) return fine;
    std::string_view ignored;
    if (d.is(d[k], "MovingFrame")) return r.string(v, ignored, "measured_cp.MovingFrame");
    if (d.is(d[k], "ReferenceFrame")) return r.string(v, ignored, "measured_cp.ReferenceFrame");
    if (!d.is(d[k], "Position")) return true;  // a later cisst's extra field
    if (!first_time(r, seen, 1, "measured_cp.Position")) return false;
    if (!r.object(v, "measured_cp.Position")) return false;
    uint32_t parts = 0;
    const bool inner = r.members(v, [&](std::size_t k2, std::size_t v2) {
      if (d.is(d[k2], "Rotation")) {
        parts |= 1;
        return r.rotation(v2, out.R, "measured_cp.Position.Rotation");
      }
      if (d.is(d[k2], "Translation")) {
        parts |= 2;
        return r.vector(v2, out.p, 3, "measured_cp.Position.Translation") &&
               r.bounded(out.p, 3, kMaxPosition, "measured_cp.Position.Translation");
      }
      return true;
    });
    if (!inner) return false;
    if (parts != 3) return r.fail(Reject::kMalformed, "Rotation and Translation", "measured_cp.Position");
    return true;
  });
  if (!ok) return false;
  if (seen == 0) return r.fail(Reject::kMalformed, "a Position", "measured_cp");
  // cisst always writes it (mtsGenericObject): the arm's clock is what
  // orders the samples, and one without it cannot be judged fresh.
  if (!out.has_timestamp)
    return r.fail(Reject::kMalformed, "a Timestamp (s, the arm's clock)", "measured_cp.Timestamp");
  return true;
}

bool parse_twist(Reader& r, std::size_t obj, TwistMessage& out) noexcept {
  const JsonDoc& d = r.doc();
  if (!r.object(obj, "measured_cv")) return false;
  uint32_t seen = 0;
  out.valid = true;
  double timestamp = 0.0;
  const bool ok = r.members(obj, [&](std::size_t k, std::size_t v) {
    bool fine = true;
    if (generic_field(r, k, v, out.valid, timestamp, fine)) return fine;
    if (d.is(d[k], "VelocityLinear")) {
      return first_time(r, seen, 1, "measured_cv.VelocityLinear") &&
             r.vector(v, out.v, 3, "measured_cv.VelocityLinear");
    }
    if (d.is(d[k], "VelocityAngular")) {
      return first_time(r, seen, 2, "measured_cv.VelocityAngular") &&
             r.vector(v, out.w, 3, "measured_cv.VelocityAngular");
    }
    if (d.is(d[k], "Velocity")) {
      double six[6];
      if (!first_time(r, seen, 4, "measured_cv.Velocity") ||
          !r.vector(v, six, 6, "measured_cv.Velocity"))
        return false;
      std::memcpy(out.v, six, sizeof out.v);
      std::memcpy(out.w, six + 3, sizeof out.w);
      return true;
    }
    return true;
  });
  if (!ok) return false;
  if (seen != 3 && seen != 4)
    return r.fail(Reject::kMalformed, "VelocityLinear and VelocityAngular, or Velocity", "measured_cv");
  return r.bounded(out.v, 3, kMaxLinearVelocity, "measured_cv.VelocityLinear") &&
         r.bounded(out.w, 3, kMaxAngularVelocity, "measured_cv.VelocityAngular");
}

bool parse_operating_state(Reader& r, std::size_t obj, OperatingStateMessage& out) noexcept {
  const JsonDoc& d = r.doc();
  if (!r.object(obj, "operating_state")) return false;
  uint32_t seen = 0;
  bool valid = true;
  double timestamp = 0.0;
  const bool ok = r.members(obj, [&](std::size_t k, std::size_t v) {
    bool fine = true;
    if (generic_field(r, k, v, valid, timestamp, fine)) return fine;
    if (d.is(d[k], "State")) {
      if (!first_time(r, seen, 1, "operating_state.State")) return false;
      static constexpr const char* kNames[] = {"UNDEFINED", "DISABLED", "ENABLED", "PAUSED", "FAULT"};
      if (d[v].type == JsonType::kNumber) {
        double n = -1;
        if (!r.number(v, n, "operating_state.State")) return false;
        for (int s = 0; s < 5; ++s)
          if (n == s) {
            out.state = static_cast<OperatingState>(s);
            return true;
          }
        return r.fail(Reject::kValue, "a StateType (0 to 4)", "operating_state.State");
      }
      std::string_view name;
      if (!r.string(v, name, "operating_state.State")) return false;
      for (int s = 0; s < 5; ++s)
        if (name == kNames[s]) {
          out.state = static_cast<OperatingState>(s);
          return true;
        }
      return r.fail(Reject::kValue, "UNDEFINED, DISABLED, ENABLED, PAUSED or FAULT",
                    "operating_state.State");
    }
    if (d.is(d[k], "IsHomed")) {
      return first_time(r, seen, 2, "operating_state.IsHomed") &&
             r.boolean(v, out.is_homed, "operating_state.IsHomed");
    }
    if (d.is(d[k], "IsBusy")) {
      return first_time(r, seen, 4, "operating_state.IsBusy") &&
             r.boolean(v, out.is_busy, "operating_state.IsBusy");
    }
    return true;
  });
  if (!ok) return false;
  if ((seen & 3) != 3) return r.fail(Reject::kMalformed, "State and IsHomed", "operating_state");
  return true;
}

bool parse_button(Reader& r, std::size_t v, std::string_view key, ButtonMessage& out) noexcept {
  const JsonDoc& d = r.doc();
  out.event = ButtonEvent::kNoType;
  if (d[v].type == JsonType::kNull) return true;
  if (!r.object(v, key)) return false;
  bool valid = true;
  double timestamp = 0.0;
  return r.members(v, [&](std::size_t k2, std::size_t v2) {
    bool fine = true;
    if (generic_field(r, k2, v2, valid, timestamp, fine)) return fine;
    if (!d.is(d[k2], "Type")) return true;
    static constexpr const char* kNames[] = {"PRESSED", "RELEASED", "CLICKED", "DOUBLE_CLICKED",
                                             "UNDEFINED"};
    if (d[v2].type == JsonType::kNumber) {
      double n = -1;
      if (!r.number(v2, n, key)) return false;
      for (int s = 0; s < 5; ++s)
        if (n == s) {
          out.event = static_cast<ButtonEvent>(s);
          return true;
        }
      return r.fail(Reject::kValue, "an EventType (0 to 4)", key);
    }
    std::string_view name;
    if (!r.string(v2, name, key)) return false;
    for (int s = 0; s < 5; ++s)
      if (name == kNames[s]) {
        out.event = static_cast<ButtonEvent>(s);
        return true;
      }
    return r.fail(Reject::kValue, "PRESSED, RELEASED, CLICKED, DOUBLE_CLICKED or UNDEFINED", key);
  });
}

bool parse_half(Reader& r, std::size_t obj, HalfPlaneGains& out, std::string_view field) noexcept {
  const JsonDoc& d = r.doc();
  if (!r.object(obj, field)) return false;
  uint32_t seen = 0;
  const bool ok = r.members(obj, [&](std::size_t k, std::size_t v) {
    struct Slot {
      const char* name;
      double* data;
    };
    const Slot slots[] = {{"P", out.P}, {"D", out.D}, {"Bias", out.Bias}, {"Deadband", out.Deadband}};
    for (uint32_t s = 0; s < 4; ++s) {
      if (!d.is(d[k], slots[s].name)) continue;
      return first_time(r, seen, 1u << s, field) && r.vector(v, slots[s].data, 3, field);
    }
    return true;
  });
  if (!ok) return false;
  if (seen != 15) return r.fail(Reject::kMalformed, "P, D, Bias and Deadband", field);
  return true;
}

bool parse_impedance(Reader& r, std::size_t obj, CartesianImpedance& out) noexcept {
  const JsonDoc& d = r.doc();
  if (!r.object(obj, "servo_ci")) return false;
  uint32_t seen = 0;
  bool valid = true;
  double timestamp = 0.0;
  const bool ok = r.members(obj, [&](std::size_t k, std::size_t v) {
    bool fine = true;
    if (generic_field(r, k, v, valid, timestamp, fine)) return fine;
    if (d.is(d[k], "ForceOrientation"))
      return first_time(r, seen, 1, "servo_ci.ForceOrientation") &&
             r.rotation(v, out.ForceOrientation, "servo_ci.ForceOrientation");
    if (d.is(d[k], "ForcePosition"))
      return first_time(r, seen, 2, "servo_ci.ForcePosition") &&
             r.vector(v, out.ForcePosition, 3, "servo_ci.ForcePosition");
    if (d.is(d[k], "TorqueOrientation"))
      return first_time(r, seen, 4, "servo_ci.TorqueOrientation") &&
             r.rotation(v, out.TorqueOrientation, "servo_ci.TorqueOrientation");
    struct Half {
      const char* key;
      const char* field;
      HalfPlaneGains* gains;
    };
    const Half halves[] = {
        {"PositionPositive", "servo_ci.PositionPositive", &out.PositionPositive},
        {"PositionNegative", "servo_ci.PositionNegative", &out.PositionNegative},
        {"OrientationPositive", "servo_ci.OrientationPositive", &out.OrientationPositive},
        {"OrientationNegative", "servo_ci.OrientationNegative", &out.OrientationNegative}};
    for (uint32_t h = 0; h < 4; ++h) {
      if (!d.is(d[k], halves[h].key)) continue;
      return first_time(r, seen, 8u << h, halves[h].field) &&
             parse_half(r, v, *halves[h].gains, halves[h].field);
    }
    return true;
  });
  if (!ok) return false;
  if (seen != 127)
    return r.fail(Reject::kMalformed,
                  "every field: ForceOrientation, ForcePosition, TorqueOrientation and the four halves",
                  "servo_ci");
  return true;
}

}  // namespace

uint32_t button_bit(std::string_view key) noexcept {
  struct Name {
    const char* key;
    uint32_t bit;
  };
  static constexpr Name kNames[] = {
      {"Clutch", VFIX_BUTTON_CLUTCH},   {"clutch", VFIX_BUTTON_CLUTCH},
      {"Coag", VFIX_BUTTON_COAG},       {"coag", VFIX_BUTTON_COAG},
      {"Camera", VFIX_BUTTON_CAMERA},   {"camera", VFIX_BUTTON_CAMERA},
      {"BiCoag", VFIX_BUTTON_BICOAG},   {"bicoag", VFIX_BUTTON_BICOAG},
      {"OperatorPresent", VFIX_BUTTON_OPERATOR}, {"operator_present", VFIX_BUTTON_OPERATOR},
      {"operator", VFIX_BUTTON_OPERATOR}};
  for (const Name& n : kNames)
    if (key == n.key) return n.bit;
  return 0;
}

bool parse_streamer_datagram(std::string_view datagram, StreamerMessage& out,
                             ParseError& error) noexcept {
  out = StreamerMessage{};
  JsonDoc doc;
  if (!doc.parse(datagram, error)) return false;
  Reader r(doc, error);
  if (!r.object(0, "(datagram)")) return false;
  uint32_t seen = 0;
  return r.members(0, [&](std::size_t k, std::size_t v) {
    const std::string_view key = doc.text(doc[k]);
    if (key == "measured_cp")
      return first_time(r, seen, 1, key) && parse_pose(r, v, out.cp) && (out.has_cp = true);
    if (key == "measured_cv")
      return first_time(r, seen, 2, key) && parse_twist(r, v, out.cv) && (out.has_cv = true);
    if (key == "operating_state")
      return first_time(r, seen, 4, key) && parse_operating_state(r, v, out.operating_state) &&
             (out.has_operating_state = true);
    const uint32_t bit = button_bit(key);
    // "Button" is what every dVRK button interface names its event: one
    // streamer per pedal, each telling vfix only that "a" button changed.
    const bool generic = key == "Button";
    if ((bit == 0 && !generic) || out.button_count >= kMaxButtonsPerDatagram) {
      ++out.unknown_keys;
      return true;
    }
    ButtonMessage& b = out.buttons[out.button_count];
    b.bit = bit;
    b.generic = generic;
    if (!parse_button(r, v, key, b)) return false;
    ++out.button_count;
    return true;
  });
}

const char* state_command_name(StateCommand c) noexcept {
  switch (c) {
    case StateCommand::kEnable: return "enable";
    case StateCommand::kDisable: return "disable";
    case StateCommand::kHome: return "home";
    case StateCommand::kUnhome: return "unhome";
    case StateCommand::kPause: return "pause";
    case StateCommand::kResume: return "resume";
  }
  return "disable";
}

bool state_command_from_name(std::string_view name, StateCommand& out) noexcept {
  for (int c = 0; c < 6; ++c)
    if (name == state_command_name(static_cast<StateCommand>(c))) {
      out = static_cast<StateCommand>(c);
      return true;
    }
  return false;
}

bool parse_client_datagram(std::string_view datagram, ClientMessage& out,
                           ParseError& error) noexcept {
  out = ClientMessage{};
  JsonDoc doc;
  if (!doc.parse(datagram, error)) return false;
  Reader r(doc, error);
  if (!r.object(0, "(datagram)")) return false;
  uint32_t seen = 0;
  return r.members(0, [&](std::size_t k, std::size_t v) {
    const std::string_view key = doc.text(doc[k]);
    if (key == "servo_ci")
      return first_time(r, seen, 1, key) && parse_impedance(r, v, out.servo_ci) &&
             (out.has_servo_ci = true);
    if (key == "state_command")
      return first_time(r, seen, 2, key) && (out.has_state_command = true);
    if (key == "body/servo_cf")
      return first_time(r, seen, 4, key) && (out.has_servo_cf = true);
    ++out.unknown_keys;
    return true;
  });
}

}  // namespace vfix::devio
