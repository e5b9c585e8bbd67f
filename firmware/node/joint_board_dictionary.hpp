// The object dictionary of a joint board (CiA 301 communication objects, CiA 402 drive
// objects, manufacturer objects 0x2110-0x2124) with its defaults. Units: torques in per
// mille of the motor rated torque 0x6076 (mN m), positions in encoder increments.
// joint_board_objects() is the one table of the board's objects: it builds the dictionary
// and is what `antsm eds` reads for the EDS (CiA 306) and the README table
// (joint_board_table()). The typed keys in `entry` are how the board reads and writes its
// objects. The rules between objects (PDO COB-IDs and mappings, the error history, the
// event timer) are the board's access policy (joint_board_access.hpp).
#pragma once

#include "firmware/node/firmware_version.hpp"
#include "firmware/node/joint_rating.hpp"
#include "firmware/protocol/cob_id.hpp"
#include "firmware/protocol/object_dictionary.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace antsm::node {

inline constexpr std::size_t kJointBoardObjects = 72;
using JointBoardDictionary = protocol::ObjectDictionary<kJointBoardObjects>;

// Entries of the pre-defined error field 0x1003 (the newest at sub 1).
inline constexpr std::uint8_t kErrorHistoryLength = 4;

namespace od {
inline constexpr std::uint16_t kDeviceType = 0x1000;
inline constexpr std::uint16_t kErrorRegister = 0x1001;
inline constexpr std::uint16_t kPreDefinedErrors = 0x1003;  // sub 0 count, 1.. newest first
inline constexpr std::uint16_t kCobIdSync = 0x1005;
inline constexpr std::uint16_t kCyclePeriod = 0x1006;  // SYNC period, us
inline constexpr std::uint16_t kSyncWindow = 0x1007;   // synchronous window length, us
inline constexpr std::uint16_t kDeviceName = 0x1008;
inline constexpr std::uint16_t kSoftwareVersion = 0x100A;
inline constexpr std::uint16_t kCobIdEmcy = 0x1014;
inline constexpr std::uint16_t kProducerHeartbeat = 0x1017;   // ms
inline constexpr std::uint16_t kIdentity = 0x1018;            // sub 1..4
inline constexpr std::uint16_t kErrorBehaviour = 0x1029;      // sub 1: communication error
inline constexpr std::uint16_t kRpdo1Communication = 0x1400;  // sub 1 COB-ID, 2 type, 5 timer
inline constexpr std::uint16_t kRpdo1Mapping = 0x1600;
inline constexpr std::uint16_t kTpdo1Communication = 0x1800;  // sub 1 COB-ID, 2 type
inline constexpr std::uint16_t kTpdo1Mapping = 0x1A00;
// RPDO transmission types (CiA 301 7.5.2.35): 0-240 synchronous, the target takes effect
// at the next SYNC; 254/255 event-driven, it takes effect on reception.
inline constexpr std::uint8_t kTransmissionSynchronous = 1;
inline constexpr std::uint8_t kTransmissionEventDriven = 255;
// 0x1029 values (CiA 301 7.5.2.32).
inline constexpr std::uint8_t kErrorToPreOperational = 0;
inline constexpr std::uint8_t kErrorNoStateChange = 1;
inline constexpr std::uint8_t kErrorToStopped = 2;
inline constexpr std::uint16_t kControlword = 0x6040;
inline constexpr std::uint16_t kStatusword = 0x6041;
inline constexpr std::uint16_t kModeOfOperation = 0x6060;
inline constexpr std::uint16_t kModeDisplay = 0x6061;
inline constexpr std::uint16_t kPositionActual = 0x6064;
inline constexpr std::uint16_t kVelocityActual = 0x606C;  // INT32, increments/s
inline constexpr std::uint16_t kTargetTorque = 0x6071;
inline constexpr std::uint16_t kMaxTorque = 0x6072;          // per mille
inline constexpr std::uint16_t kTorqueActual = 0x6077;       // per mille
inline constexpr std::uint16_t kRatedTorque = 0x6076;        // mN m
inline constexpr std::uint16_t kSoftwareLimits = 0x607D;     // sub 1 min, sub 2 max (increments)
inline constexpr std::uint16_t kEncoderResolution = 0x608F;  // increments per motor revolutions
inline constexpr std::uint16_t kSupportedDriveModes = 0x6502;
inline constexpr std::uint16_t kVelocity16 = 0x2110;        // INT16, 1 mrad/s
inline constexpr std::uint16_t kVelocityFilter = 0x2111;    // fast-loop filter time constant, us
inline constexpr std::uint16_t kWatchdogPeriods = 0x2120;   // SYNC periods without command
inline constexpr std::uint16_t kWatchdogReaction = 0x2121;  // 0 torque off, 1 viscous brake
inline constexpr std::uint16_t kBrakeDamping = 0x2122;      // mN m s / rad
inline constexpr std::uint16_t kBrakeTorqueCap = 0x2123;    // per mille
inline constexpr std::uint16_t kCommandSlot = 0x2124;       // this joint's slot in the command PDO
inline constexpr std::uint16_t kRejectLimit = 0x2125;       // rejected commands in a row: fault
inline constexpr std::uint16_t kRejectedCommands = 0x2126;  // rejected commands since boot
inline constexpr std::uint16_t kAliveStep = 0x2127;         // alive counter: largest step
inline constexpr std::uint32_t kDeviceTypeServoDrive = 0x00020192;  // CiA 402, servo drive
inline constexpr std::uint32_t kModeBitCst = 1U << 9U;  // 0x6502: cyclic synchronous torque
// COB-ID bits (CiA 301 7.5.2.33/35): 31 the object does not exist / is not valid, 30 no
// RTR allowed (TPDO) or SYNC generation (0x1005), 29 a 29-bit identifier.
inline constexpr std::uint32_t kCobInvalid = 1U << 31U;
inline constexpr std::uint32_t kCobBit30 = 1U << 30U;
inline constexpr std::uint32_t kCobExtended = 1U << 29U;
inline constexpr std::uint32_t kCobCanIdMask = 0x7FF;
// A mapping entry (CiA 301 7.5.2.36): index << 16 | sub-index << 8 | length in bits.
constexpr std::uint32_t mapping(std::uint16_t index, std::uint8_t sub, std::uint8_t bits) {
  return (static_cast<std::uint32_t>(index) << 16U) | (static_cast<std::uint32_t>(sub) << 8U) |
         bits;
}
inline constexpr std::uint16_t kDummyInt16 = 0x0003;  // CiA 301 dummy mapping of an INT16
}  // namespace od

namespace entry {
using protocol::OdKey;
using protocol::OdTextKey;
inline constexpr OdKey<std::uint32_t> kDeviceType{od::kDeviceType};
inline constexpr OdKey<std::uint8_t> kErrorRegister{od::kErrorRegister};
inline constexpr OdKey<std::uint8_t> kErrorCount{od::kPreDefinedErrors, 0};
constexpr OdKey<std::uint32_t> error_history(std::uint8_t k) {
  return OdKey<std::uint32_t>{od::kPreDefinedErrors, k};
}
inline constexpr OdKey<std::uint32_t> kSyncCobId{od::kCobIdSync};
inline constexpr OdKey<std::uint32_t> kCyclePeriod{od::kCyclePeriod};
inline constexpr OdKey<std::uint32_t> kSyncWindow{od::kSyncWindow};
inline constexpr OdTextKey kDeviceName{od::kDeviceName};
inline constexpr OdTextKey kSoftwareVersion{od::kSoftwareVersion};
inline constexpr OdKey<std::uint32_t> kEmcyCobId{od::kCobIdEmcy};
inline constexpr OdKey<std::uint16_t> kProducerHeartbeat{od::kProducerHeartbeat};
inline constexpr OdKey<std::uint8_t> kIdentityEntries{od::kIdentity, 0};
inline constexpr OdKey<std::uint32_t> kVendorId{od::kIdentity, 1};
inline constexpr OdKey<std::uint32_t> kProductCode{od::kIdentity, 2};
inline constexpr OdKey<std::uint32_t> kRevisionNumber{od::kIdentity, 3};
inline constexpr OdKey<std::uint32_t> kSerialNumber{od::kIdentity, 4};
inline constexpr OdKey<std::uint8_t> kErrorBehaviourEntries{od::kErrorBehaviour, 0};
inline constexpr OdKey<std::uint8_t> kCommunicationError{od::kErrorBehaviour, 1};
inline constexpr OdKey<std::uint8_t> kRpdo1Entries{od::kRpdo1Communication, 0};
inline constexpr OdKey<std::uint32_t> kRpdo1CobId{od::kRpdo1Communication, 1};
inline constexpr OdKey<std::uint8_t> kRpdo1Transmission{od::kRpdo1Communication, 2};
inline constexpr OdKey<std::uint16_t> kRpdo1EventTimer{od::kRpdo1Communication, 5};
inline constexpr OdKey<std::uint8_t> kRpdo1MappedCount{od::kRpdo1Mapping, 0};
constexpr OdKey<std::uint32_t> rpdo1_map(std::uint8_t k) {
  return OdKey<std::uint32_t>{od::kRpdo1Mapping, k};
}
inline constexpr OdKey<std::uint8_t> kTpdo1Entries{od::kTpdo1Communication, 0};
inline constexpr OdKey<std::uint32_t> kTpdo1CobId{od::kTpdo1Communication, 1};
inline constexpr OdKey<std::uint8_t> kTpdo1Transmission{od::kTpdo1Communication, 2};
inline constexpr OdKey<std::uint8_t> kTpdo1MappedCount{od::kTpdo1Mapping, 0};
constexpr OdKey<std::uint32_t> tpdo1_map(std::uint8_t k) {
  return OdKey<std::uint32_t>{od::kTpdo1Mapping, k};
}
inline constexpr OdKey<std::uint16_t> kControlword{od::kControlword};
inline constexpr OdKey<std::uint16_t> kStatusword{od::kStatusword};
inline constexpr OdKey<std::int8_t> kModeOfOperation{od::kModeOfOperation};
inline constexpr OdKey<std::int8_t> kModeDisplay{od::kModeDisplay};
inline constexpr OdKey<std::int32_t> kPositionActual{od::kPositionActual};
inline constexpr OdKey<std::int32_t> kVelocityActual{od::kVelocityActual};
inline constexpr OdKey<std::int16_t> kTargetTorque{od::kTargetTorque};
inline constexpr OdKey<std::uint16_t> kMaxTorque{od::kMaxTorque};
inline constexpr OdKey<std::int16_t> kTorqueActual{od::kTorqueActual};
inline constexpr OdKey<std::uint32_t> kRatedTorque{od::kRatedTorque};
inline constexpr OdKey<std::uint8_t> kSoftwareLimitEntries{od::kSoftwareLimits, 0};
inline constexpr OdKey<std::int32_t> kPositionMin{od::kSoftwareLimits, 1};
inline constexpr OdKey<std::int32_t> kPositionMax{od::kSoftwareLimits, 2};
inline constexpr OdKey<std::uint8_t> kEncoderResolutionEntries{od::kEncoderResolution, 0};
inline constexpr OdKey<std::uint32_t> kEncoderIncrements{od::kEncoderResolution, 1};
inline constexpr OdKey<std::uint32_t> kMotorRevolutions{od::kEncoderResolution, 2};
inline constexpr OdKey<std::uint32_t> kSupportedDriveModes{od::kSupportedDriveModes};
inline constexpr OdKey<std::int16_t> kVelocity16{od::kVelocity16};
inline constexpr OdKey<std::uint16_t> kVelocityFilter{od::kVelocityFilter};
inline constexpr OdKey<std::uint8_t> kWatchdogPeriods{od::kWatchdogPeriods};
inline constexpr OdKey<std::uint8_t> kWatchdogReaction{od::kWatchdogReaction};
inline constexpr OdKey<std::uint16_t> kBrakeDamping{od::kBrakeDamping};
inline constexpr OdKey<std::uint16_t> kBrakeTorqueCap{od::kBrakeTorqueCap};
inline constexpr OdKey<std::uint8_t> kCommandSlot{od::kCommandSlot};
inline constexpr OdKey<std::uint8_t> kRejectLimit{od::kRejectLimit};
inline constexpr OdKey<std::uint16_t> kRejectedCommands{od::kRejectedCommands};
inline constexpr OdKey<std::uint8_t> kAliveStep{od::kAliveStep};
}  // namespace entry

// The command PDO's layout (joint_pdo.hpp): three INT16 torque slots, this board's mapped
// to 0x6071 and the others to the dummy INT16, then the shared controlword; and the
// feedback PDO's: position, 16-bit velocity, statusword. These are the only mappings the
// board's codecs implement: another is refused (joint_board_access.hpp).
inline constexpr std::uint8_t kRpdo1MappedObjects = 4;
inline constexpr std::uint8_t kTpdo1MappedObjects = 3;
constexpr std::uint32_t rpdo1_default_map(std::uint8_t slot, std::uint8_t sub) {
  if (sub == kRpdo1MappedObjects) {
    return od::mapping(od::kControlword, 0, 16);
  }
  return sub == slot + 1 ? od::mapping(od::kTargetTorque, 0, 16)
                         : od::mapping(od::kDummyInt16, 0, 16);
}
inline constexpr std::array<std::uint32_t, kTpdo1MappedObjects> kTpdo1Map{
    od::mapping(od::kPositionActual, 0, 32), od::mapping(od::kVelocity16, 0, 16),
    od::mapping(od::kStatusword, 0, 16)};

// Defaults that a project's set-up (or an SDO client) overrides: the Phantom Omni joint 1
// of Table 3.4 (0.30 N m) with a 15,000-count encoder. The rating is the hardware's and no
// client changes it; the self-test refuses defaults beyond it.
struct JointBoardDefaults {
  JointRating rating{};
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
  // The CiA 301 default is 0 (pre-operational); 1 keeps the board operational after an
  // RPDO timeout, so that its own fault reaction 0x2121 (the viscous brake) can act.
  std::uint8_t communication_error = od::kErrorNoStateChange;
  std::uint8_t reject_limit = 3;  // a master whose commands cannot be applied faults the drive
};

// The RPDO event timer 0x1400:05 (ms) that the watchdog 0x2120 (SYNC periods) gives at the
// cycle period 0x1006 (us): the time-based watchdog trips after (0x2120 + 1) periods,
// rounded up to whole milliseconds.
constexpr std::uint16_t rpdo_event_timer_ms(std::uint8_t watchdog_periods, std::uint32_t cycle_us) {
  const std::uint64_t us = (std::uint64_t{watchdog_periods} + 1U) * cycle_us;
  const std::uint64_t ms = (us + 999U) / 1000U;
  return static_cast<std::uint16_t>(ms > 0xFFFFU ? 0xFFFFU : ms);
}

// The table: one row per object (protocol::OdRows says what a row is), handed to `row` in
// turn, so building the dictionary needs no copy of the whole table. A range not given is
// the full range of the type. `node_id` enters the defaults marked kNodeRelative. In two
// parts: the CiA 301 communication objects, then the drive's (CiA 402, manufacturer).
template <typename Row>
constexpr void joint_board_communication_objects(const JointBoardDefaults& v, std::uint8_t node_id,
                                                 Row&& row) {
  using enum protocol::OdAccess;
  using protocol::OdObject;
  using protocol::od_flag::kNodeRelative;
  using protocol::od_flag::kPdoMappable;
  const std::uint32_t node = node_id;
  row("Device type", entry::kDeviceType, kConst, od::kDeviceTypeServoDrive);
  row("Error register", entry::kErrorRegister, kReadOnly, 0, kPdoMappable);
  row.object("Pre-defined error field", od::kPreDefinedErrors, OdObject::kArray);
  // Only 0 may be written (it clears the history); the board counts up to the length.
  row("Number of errors", entry::kErrorCount, kReadWrite, 0, kErrorHistoryLength, 0);
  row("Standard error field 1", entry::error_history(1), kReadOnly, 0);
  row("Standard error field 2", entry::error_history(2), kReadOnly, 0);
  row("Standard error field 3", entry::error_history(3), kReadOnly, 0);
  row("Standard error field 4", entry::error_history(4), kReadOnly, 0);
  row("COB-ID SYNC", entry::kSyncCobId, kReadWrite, 0x80);
  row("Communication cycle period", entry::kCyclePeriod, kReadWrite, 100, 1'000'000, v.cycle_us);
  // 0: no window; otherwise a command later than this after SYNC is not applied.
  row("Synchronous window length", entry::kSyncWindow, kReadWrite, 0, 1'000'000, 0);
  row("Manufacturer device name", entry::kDeviceName, "antsm joint board");
  row("Manufacturer software version", entry::kSoftwareVersion, kFirmwareVersion);
  row("COB-ID EMCY", entry::kEmcyCobId, kReadWrite, 0x80 + node, kNodeRelative);
  row("Producer heartbeat time", entry::kProducerHeartbeat, kReadWrite, v.heartbeat_ms);
  row.object("Identity object", od::kIdentity, OdObject::kRecord);
  row("Highest sub-index supported", entry::kIdentityEntries, kConst, 4, 4, 4);
  row("Vendor-ID", entry::kVendorId, kReadOnly, v.vendor_id);
  row("Product code", entry::kProductCode, kReadOnly, v.product_code);
  row("Revision number", entry::kRevisionNumber, kReadOnly, v.revision);
  row("Serial number", entry::kSerialNumber, kReadOnly, v.serial);
  row.object("Error behaviour", od::kErrorBehaviour, OdObject::kArray);
  row("Highest sub-index supported", entry::kErrorBehaviourEntries, kConst, 1, 1, 1);
  row("Communication error", entry::kCommunicationError, kReadWrite, 0, 2, v.communication_error);
  row.object("RPDO1 communication parameter", od::kRpdo1Communication, OdObject::kRecord);
  row("Highest sub-index supported", entry::kRpdo1Entries, kConst, 5, 5, 5);
  row("COB-ID used by RPDO", entry::kRpdo1CobId, kReadWrite, v.rpdo_cob_id);
  // 241-253 are reserved (refused); the board treats every value below 241 as synchronous.
  row("Transmission type", entry::kRpdo1Transmission, kReadWrite, v.rpdo_transmission);
  // The command watchdog in milliseconds (0x2120 in SYNC periods is the same limit).
  row("Event timer", entry::kRpdo1EventTimer, kReadWrite, 1, 0xFFFF,
      rpdo_event_timer_ms(v.watchdog_periods, v.cycle_us));
  row.object("RPDO1 mapping parameter", od::kRpdo1Mapping, OdObject::kRecord);
  row("Number of mapped objects", entry::kRpdo1MappedCount, kReadWrite, 0, kRpdo1MappedObjects,
      kRpdo1MappedObjects);
  row("Mapped object 1", entry::rpdo1_map(1), kReadWrite, rpdo1_default_map(v.slot, 1));
  row("Mapped object 2", entry::rpdo1_map(2), kReadWrite, rpdo1_default_map(v.slot, 2));
  row("Mapped object 3", entry::rpdo1_map(3), kReadWrite, rpdo1_default_map(v.slot, 3));
  row("Mapped object 4", entry::rpdo1_map(4), kReadWrite, rpdo1_default_map(v.slot, 4));
  row.object("TPDO1 communication parameter", od::kTpdo1Communication, OdObject::kRecord);
  row("Highest sub-index supported", entry::kTpdo1Entries, kConst, 2, 2, 2);
  row("COB-ID used by TPDO", entry::kTpdo1CobId, kReadWrite, od::kCobBit30 + 0x180 + node,
      kNodeRelative);
  // Synchronous: sent on every n-th SYNC, n = 1..240.
  row("Transmission type", entry::kTpdo1Transmission, kReadWrite, 1, 240, 1);
  row.object("TPDO1 mapping parameter", od::kTpdo1Mapping, OdObject::kRecord);
  row("Number of mapped objects", entry::kTpdo1MappedCount, kReadWrite, 0, kTpdo1MappedObjects,
      kTpdo1MappedObjects);
  row("Mapped object 1", entry::tpdo1_map(1), kReadWrite, kTpdo1Map[0]);
  row("Mapped object 2", entry::tpdo1_map(2), kReadWrite, kTpdo1Map[1]);
  row("Mapped object 3", entry::tpdo1_map(3), kReadWrite, kTpdo1Map[2]);
}

template <typename Row>
constexpr void joint_board_drive_objects(const JointBoardDefaults& v, Row&& row) {
  using enum protocol::OdAccess;
  using protocol::OdObject;
  using protocol::od_flag::kPdoMappable;
  row("Controlword", entry::kControlword, kReadWrite, 0, kPdoMappable);
  row("Statusword", entry::kStatusword, kReadOnly, 0, kPdoMappable);
  row("Modes of operation", entry::kModeOfOperation, kReadWrite, 10, 10, 10);
  row("Modes of operation display", entry::kModeDisplay, kReadOnly, 10);
  row("Position actual value", entry::kPositionActual, kReadOnly, 0, kPdoMappable);
  // The feedback PDO carries the 16-bit 0x2110 instead, to fit one frame with 0x6041.
  row("Velocity actual value (increments/s)", entry::kVelocityActual, kReadOnly, 0, kPdoMappable);
  row("Target torque", entry::kTargetTorque, kReadWrite, -v.max_torque_permille,
      v.max_torque_permille, 0, kPdoMappable);
  row("Max torque", entry::kMaxTorque, kReadWrite, 0, 3000, v.max_torque_permille);
  row("Torque actual value", entry::kTorqueActual, kReadOnly, 0, kPdoMappable);
  row("Motor rated torque", entry::kRatedTorque, kReadWrite, 1, 100'000, v.rated_torque_mnm);
  row.object("Software position limit", od::kSoftwareLimits, OdObject::kArray);
  row("Highest sub-index supported", entry::kSoftwareLimitEntries, kConst, 2, 2, 2);
  row("Min position limit", entry::kPositionMin, kReadWrite, v.position_min);
  row("Max position limit", entry::kPositionMax, kReadWrite, v.position_max);
  row.object("Position encoder resolution", od::kEncoderResolution, OdObject::kRecord);
  row("Highest sub-index supported", entry::kEncoderResolutionEntries, kConst, 2, 2, 2);
  row("Encoder increments", entry::kEncoderIncrements, kReadWrite, 1, 1 << 24, v.encoder_counts);
  row("Motor revolutions", entry::kMotorRevolutions, kReadWrite, 1, 1 << 16, 1);
  row("Supported drive modes", entry::kSupportedDriveModes, kConst, od::kModeBitCst);
  row("Velocity actual (mrad/s)", entry::kVelocity16, kReadOnly, 0, kPdoMappable);
  row("Velocity filter time constant (us)", entry::kVelocityFilter, kReadWrite,
      v.velocity_filter_us);
  row("Watchdog periods", entry::kWatchdogPeriods, kReadWrite, 1, 255, v.watchdog_periods);
  row("Watchdog reaction", entry::kWatchdogReaction, kReadWrite, 0, 1, v.watchdog_reaction);
  row("Brake damping (mN m s/rad)", entry::kBrakeDamping, kReadWrite, v.brake_damping);
  row("Brake torque cap", entry::kBrakeTorqueCap, kReadWrite, 0, 1000, v.brake_cap_permille);
  row("Command slot", entry::kCommandSlot, kReadWrite, 0, 2, v.slot);
  row("Rejected commands before fault", entry::kRejectLimit, kReadWrite, 1, 255, v.reject_limit);
  row("Rejected commands", entry::kRejectedCommands, kReadOnly, 0);
  // 0: no check (a master that does not count); n: the controlword's counter moves 1..n.
  row("Command alive counter step", entry::kAliveStep, kReadWrite, 0, 15, 0);
}

template <typename Row>
constexpr void joint_board_objects(const JointBoardDefaults& v, std::uint8_t node_id, Row&& row) {
  joint_board_communication_objects(v, node_id, row);
  joint_board_drive_objects(v, row);
}

// The node-ID a generator builds the table with (kNodeRelative defaults subtract it).
inline constexpr std::uint8_t kTableNodeId = 1;

inline constexpr std::size_t kJointBoardRows = protocol::od_row_count(
    [](auto&& rows) { joint_board_objects(JointBoardDefaults{}, kTableNodeId, rows); });

// The table as an array, headers included (for a generator and the checks below; the board
// builds from rows).
constexpr std::array<protocol::OdRow, kJointBoardRows> joint_board_table(
    const JointBoardDefaults& v = {}, std::uint8_t node_id = kTableNodeId) {
  return protocol::od_row_array<kJointBoardRows>(
      [&](auto&& rows) { joint_board_objects(v, node_id, rows); });
}
static_assert(protocol::od_table_valid(joint_board_table()));
static_assert(protocol::od_entry_count(joint_board_table()) <= kJointBoardObjects);

// What the board does with each row of its table: add it to a new dictionary, or restore
// its value after an NMT reset (communication objects only, or all). One type for both, so
// the table's code is in the image once.
struct JointBoardTableUse {
  JointBoardDictionary* d = nullptr;
  bool restore = false;
  bool communication_only = false;
  bool ok = true;
  void operator()(const protocol::OdRow& r) {
    const protocol::OdEntry& e = r.entry;
    if (r.header) {
      return;
    }
    if (!restore) {
      ok = d->add(e, r.text) && ok;
    } else if (e.type != protocol::OdType::kVisibleString &&
               (!communication_only || e.index < 0x2000)) {
      d->set_range(e.index, e.sub, e.min, e.max);  // a range that followed another object
      d->set(e.index, e.sub, e.value);
    }
  }
};

inline bool build_joint_board_dictionary(JointBoardDictionary& d, const JointBoardDefaults& v,
                                         std::uint8_t node_id = kTableNodeId) {
  protocol::OdRows<JointBoardTableUse> rows{JointBoardTableUse{&d}};
  joint_board_objects(v, node_id, rows);
  return rows.f.ok && d.ok();
}

// The board's dictionary, sealed, so the slots found in it stay where they point. A failed
// build shows in ok(); a bad node-ID fails the board's self-test first and leaves the
// dictionary empty (every read 0).
inline JointBoardDictionary sealed_joint_board_dictionary(std::uint8_t node_id,
                                                          const JointBoardDefaults& d) {
  JointBoardDictionary od;
  if (protocol::valid_node_id(node_id)) {
    build_joint_board_dictionary(od, d, node_id);
  }
  od.seal();
  return od;
}

// An NMT reset's restore (CiA 301 7.2.8.3.2): reset communication the communication objects
// 0x1000-0x1FFF, reset node every object, to the table's values for these defaults (row by
// row: no second dictionary on the stack); the board's process data follow at its boot.
inline void restore_power_on_values(JointBoardDictionary& od, const JointBoardDefaults& v,
                                    std::uint8_t node_id, bool communication_only) {
  protocol::OdRows<JointBoardTableUse> rows{JointBoardTableUse{&od, true, communication_only}};
  joint_board_objects(v, node_id, rows);
}

}  // namespace antsm::node
