// The object dictionary of a joint board (CiA 301 communication objects, CiA 402 drive
// objects, manufacturer objects 0x2110-0x2124) with its defaults. Units: torques in per
// mille of the motor rated torque 0x6076 (mN m), positions in encoder increments.
// joint_board_objects() is the one table of the board's objects: it builds the dictionary
// and is what a generator reads for the EDS and the README table (joint_board_table()).
// The typed keys in `entry` are how the board reads and writes its objects.
#pragma once

#include "firmware/protocol/object_dictionary.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace antsm::node {

inline constexpr std::size_t kJointBoardObjects = 40;
using JointBoardDictionary = protocol::ObjectDictionary<kJointBoardObjects>;

namespace od {
inline constexpr std::uint16_t kDeviceType = 0x1000;
inline constexpr std::uint16_t kErrorRegister = 0x1001;
inline constexpr std::uint16_t kCyclePeriod = 0x1006;         // SYNC period, us
inline constexpr std::uint16_t kProducerHeartbeat = 0x1017;   // ms
inline constexpr std::uint16_t kIdentity = 0x1018;            // sub 1..4
inline constexpr std::uint16_t kRpdo1Communication = 0x1400;  // sub 1: COB-ID, 2: type
// RPDO transmission types (CiA 301 7.5.2.35): 0-240 synchronous, the target takes effect
// at the next SYNC; 254/255 event-driven, it takes effect on reception.
inline constexpr std::uint8_t kTransmissionSynchronous = 1;
inline constexpr std::uint8_t kTransmissionEventDriven = 255;
inline constexpr std::uint16_t kControlword = 0x6040;
inline constexpr std::uint16_t kStatusword = 0x6041;
inline constexpr std::uint16_t kModeOfOperation = 0x6060;
inline constexpr std::uint16_t kModeDisplay = 0x6061;
inline constexpr std::uint16_t kPositionActual = 0x6064;
inline constexpr std::uint16_t kTargetTorque = 0x6071;
inline constexpr std::uint16_t kMaxTorque = 0x6072;          // per mille
inline constexpr std::uint16_t kTorqueActual = 0x6077;       // per mille
inline constexpr std::uint16_t kRatedTorque = 0x6076;        // mN m
inline constexpr std::uint16_t kSoftwareLimits = 0x607D;     // sub 1 min, sub 2 max (increments)
inline constexpr std::uint16_t kEncoderResolution = 0x608F;  // sub 1: increments per rev
inline constexpr std::uint16_t kVelocity16 = 0x2110;         // INT16, 1 mrad/s
inline constexpr std::uint16_t kVelocityFilter = 0x2111;     // fast-loop filter time constant, us
inline constexpr std::uint16_t kWatchdogPeriods = 0x2120;    // SYNC periods without command
inline constexpr std::uint16_t kWatchdogReaction = 0x2121;   // 0 torque off, 1 viscous brake
inline constexpr std::uint16_t kBrakeDamping = 0x2122;       // mN m s / rad
inline constexpr std::uint16_t kBrakeTorqueCap = 0x2123;     // per mille
inline constexpr std::uint16_t kCommandSlot = 0x2124;        // this joint's slot in the command PDO
inline constexpr std::uint32_t kDeviceTypeServoDrive = 0x00020192;  // CiA 402, servo drive
}  // namespace od

namespace entry {
using protocol::OdKey;
inline constexpr OdKey<std::uint32_t> kDeviceType{od::kDeviceType};
inline constexpr OdKey<std::uint8_t> kErrorRegister{od::kErrorRegister};
inline constexpr OdKey<std::uint32_t> kCyclePeriod{od::kCyclePeriod};
inline constexpr OdKey<std::uint16_t> kProducerHeartbeat{od::kProducerHeartbeat};
inline constexpr OdKey<std::uint8_t> kIdentityEntries{od::kIdentity, 0};
inline constexpr OdKey<std::uint32_t> kVendorId{od::kIdentity, 1};
inline constexpr OdKey<std::uint32_t> kProductCode{od::kIdentity, 2};
inline constexpr OdKey<std::uint32_t> kRevisionNumber{od::kIdentity, 3};
inline constexpr OdKey<std::uint32_t> kSerialNumber{od::kIdentity, 4};
inline constexpr OdKey<std::uint32_t> kRpdo1CobId{od::kRpdo1Communication, 1};
inline constexpr OdKey<std::uint8_t> kRpdo1Transmission{od::kRpdo1Communication, 2};
inline constexpr OdKey<std::uint16_t> kControlword{od::kControlword};
inline constexpr OdKey<std::uint16_t> kStatusword{od::kStatusword};
inline constexpr OdKey<std::int8_t> kModeOfOperation{od::kModeOfOperation};
inline constexpr OdKey<std::int8_t> kModeDisplay{od::kModeDisplay};
inline constexpr OdKey<std::int32_t> kPositionActual{od::kPositionActual};
inline constexpr OdKey<std::int16_t> kTargetTorque{od::kTargetTorque};
inline constexpr OdKey<std::uint16_t> kMaxTorque{od::kMaxTorque};
inline constexpr OdKey<std::int16_t> kTorqueActual{od::kTorqueActual};
inline constexpr OdKey<std::uint32_t> kRatedTorque{od::kRatedTorque};
inline constexpr OdKey<std::uint8_t> kSoftwareLimitEntries{od::kSoftwareLimits, 0};
inline constexpr OdKey<std::int32_t> kPositionMin{od::kSoftwareLimits, 1};
inline constexpr OdKey<std::int32_t> kPositionMax{od::kSoftwareLimits, 2};
inline constexpr OdKey<std::uint32_t> kEncoderIncrements{od::kEncoderResolution, 1};
inline constexpr OdKey<std::int16_t> kVelocity16{od::kVelocity16};
inline constexpr OdKey<std::uint16_t> kVelocityFilter{od::kVelocityFilter};
inline constexpr OdKey<std::uint8_t> kWatchdogPeriods{od::kWatchdogPeriods};
inline constexpr OdKey<std::uint8_t> kWatchdogReaction{od::kWatchdogReaction};
inline constexpr OdKey<std::uint16_t> kBrakeDamping{od::kBrakeDamping};
inline constexpr OdKey<std::uint16_t> kBrakeTorqueCap{od::kBrakeTorqueCap};
inline constexpr OdKey<std::uint8_t> kCommandSlot{od::kCommandSlot};
}  // namespace entry

// Defaults that a project's set-up (or an SDO client) overrides: the Phantom Omni joint 1
// of Table 3.4 (0.30 N m) with a 15,000-count encoder.
struct JointBoardDefaults {
  std::uint32_t vendor_id = 0x00000000;     // unregistered
  std::uint32_t product_code = 0x414E5453;  // "ANTS"
  std::uint32_t revision = 0x00010000;
  std::uint32_t serial = 0;
  std::uint32_t rpdo_cob_id = 0x201;  // 0x200 + arm controller node-ID 1
  std::uint8_t rpdo_transmission = od::kTransmissionSynchronous;
  std::uint8_t slot = 0;
  std::uint32_t rated_torque_mnm = 300;
  std::uint16_t max_torque_permille = 1000;
  std::uint32_t encoder_counts = 15000;
  std::int32_t position_min = -6000;  // about -144 degrees
  std::int32_t position_max = 6000;
  std::uint16_t heartbeat_ms = 100;
  std::uint32_t cycle_us = 1000;
  std::uint16_t velocity_filter_us = 0;  // 0: the plain difference of the last two samples
  std::uint8_t watchdog_periods = 3;
  std::uint8_t watchdog_reaction = 1;
  std::uint16_t brake_damping = 20;  // 0.02 N m s / rad
  std::uint16_t brake_cap_permille = 300;
};

// The table: one row per object (protocol::OdRows says what a row is), handed to `row` in
// turn, so building the dictionary needs no copy of the whole table. A range not given is
// the full range of the type.
template <typename Row>
constexpr void joint_board_objects(const JointBoardDefaults& v, Row&& row) {
  using enum protocol::OdAccess;
  row("Device type", entry::kDeviceType, kConst, od::kDeviceTypeServoDrive);
  row("Error register", entry::kErrorRegister, kReadOnly, 0);
  row("Communication cycle period", entry::kCyclePeriod, kReadWrite, 100, 1'000'000, v.cycle_us);
  row("Producer heartbeat time", entry::kProducerHeartbeat, kReadWrite, v.heartbeat_ms);
  row("Identity: highest sub-index", entry::kIdentityEntries, kConst, 4, 4, 4);
  row("Vendor-ID", entry::kVendorId, kReadOnly, v.vendor_id);
  row("Product code", entry::kProductCode, kReadOnly, v.product_code);
  row("Revision number", entry::kRevisionNumber, kReadOnly, v.revision);
  row("Serial number", entry::kSerialNumber, kReadOnly, v.serial);
  row("RPDO1 COB-ID", entry::kRpdo1CobId, kReadWrite, 0x181, 0x7FF, v.rpdo_cob_id);
  // 241-253 are reserved; the board treats every value below 254 as synchronous.
  row("RPDO1 transmission type", entry::kRpdo1Transmission, kReadWrite, v.rpdo_transmission);
  row("Controlword", entry::kControlword, kReadWrite, 0);
  row("Statusword", entry::kStatusword, kReadOnly, 0);
  row("Modes of operation", entry::kModeOfOperation, kReadWrite, 10, 10, 10);
  row("Modes of operation display", entry::kModeDisplay, kReadOnly, 10);
  row("Position actual value", entry::kPositionActual, kReadOnly, 0);
  row("Target torque", entry::kTargetTorque, kReadWrite, -v.max_torque_permille,
      v.max_torque_permille, 0);
  row("Max torque", entry::kMaxTorque, kReadWrite, 0, 3000, v.max_torque_permille);
  row("Torque actual value", entry::kTorqueActual, kReadOnly, 0);
  row("Motor rated torque", entry::kRatedTorque, kReadWrite, 1, 100'000, v.rated_torque_mnm);
  row("Software position limit: highest sub-index", entry::kSoftwareLimitEntries, kConst, 2, 2, 2);
  row("Min position limit", entry::kPositionMin, kReadWrite, v.position_min);
  row("Max position limit", entry::kPositionMax, kReadWrite, v.position_max);
  row("Encoder increments", entry::kEncoderIncrements, kReadWrite, 1, 1 << 24, v.encoder_counts);
  row("Velocity actual (mrad/s)", entry::kVelocity16, kReadOnly, 0);
  row("Velocity filter time constant (us)", entry::kVelocityFilter, kReadWrite,
      v.velocity_filter_us);
  row("Watchdog periods", entry::kWatchdogPeriods, kReadWrite, 1, 255, v.watchdog_periods);
  row("Watchdog reaction", entry::kWatchdogReaction, kReadWrite, 0, 1, v.watchdog_reaction);
  row("Brake damping (mN m s/rad)", entry::kBrakeDamping, kReadWrite, v.brake_damping);
  row("Brake torque cap", entry::kBrakeTorqueCap, kReadWrite, 0, 1000, v.brake_cap_permille);
  row("Command slot", entry::kCommandSlot, kReadWrite, 0, 2, v.slot);
}

inline constexpr std::size_t kJointBoardRows = [] {
  std::size_t n = 0;
  joint_board_objects(
      JointBoardDefaults{},
      protocol::OdRows{[&n](const char* /*name*/, const protocol::OdEntry& /*e*/) { ++n; }});
  return n;
}();
static_assert(kJointBoardRows <= kJointBoardObjects);

// The table as an array (for a generator and the checks below; the board builds from rows).
constexpr std::array<protocol::OdRow, kJointBoardRows> joint_board_table(
    const JointBoardDefaults& v = {}) {
  std::array<protocol::OdRow, kJointBoardRows> rows{};
  std::size_t k = 0;
  joint_board_objects(v, protocol::OdRows{[&](const char* name, const protocol::OdEntry& e) {
                        rows[k++] = {name, e};
                      }});
  return rows;
}
static_assert(protocol::od_table_valid(joint_board_table()));

inline bool build_joint_board_dictionary(JointBoardDictionary& d, const JointBoardDefaults& v) {
  bool ok = true;
  joint_board_objects(v, protocol::OdRows{[&](const char* /*name*/, const protocol::OdEntry& e) {
                        ok = d.add(e) && ok;
                      }});
  return ok && d.ok();
}

}  // namespace antsm::node
