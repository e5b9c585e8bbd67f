// The object dictionary of an arm controller (CiA 301 communication objects and its own
// diagnostics 0x2000-0x2005), so that a CANopen tool can identify it (0x1000, 0x1008,
// 0x1018), see how it runs its bus (SYNC producer 0x1005/0x1006, heartbeat producer 0x1017
// and consumer 0x1016 of its joint boards), what it expects of each board before starting
// it (CiA 302 0x1F84-0x1F88, sub-index = the board's node-ID, 0 = not compared) and read
// why it stopped (0x1001, 0x1003, 0x2000, a board's boot error 0x2006).
// arm_controller_objects() is its one table, from which the dictionary, the EDS (`antsm eds
// arm-controller`) and the README table are made. Nothing here changes how the controller
// runs its bus: its configuration (ArmControllerConfig) is set at composition, so these
// objects are read-only except the error history's reset 0x1003:00.
#pragma once

#include "firmware/node/arm_boot.hpp"
#include "firmware/node/arm_fault.hpp"
#include "firmware/node/firmware_version.hpp"
#include "firmware/protocol/cob_id.hpp"
#include "firmware/protocol/error_history.hpp"
#include "firmware/protocol/object_dictionary.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace antsm::node {

inline constexpr std::size_t kArmControllerObjects = 64;
using ArmControllerDictionary = protocol::ObjectDictionary<kArmControllerObjects>;
inline constexpr std::uint8_t kArmErrorHistoryLength = 4;
inline constexpr std::size_t kArmMaxJoints = 3;  // one shared command PDO

namespace acod {
inline constexpr std::uint16_t kDeviceType = 0x1000;
inline constexpr std::uint16_t kErrorRegister = 0x1001;
inline constexpr std::uint16_t kPreDefinedErrors = 0x1003;
inline constexpr std::uint16_t kCobIdSync = 0x1005;
inline constexpr std::uint16_t kCyclePeriod = 0x1006;
inline constexpr std::uint16_t kDeviceName = 0x1008;
inline constexpr std::uint16_t kSoftwareVersion = 0x100A;
inline constexpr std::uint16_t kCobIdEmcy = 0x1014;
inline constexpr std::uint16_t kConsumerHeartbeat = 0x1016;
inline constexpr std::uint16_t kProducerHeartbeat = 0x1017;
inline constexpr std::uint16_t kIdentity = 0x1018;
inline constexpr std::uint16_t kErrorBehaviour = 0x1029;  // sub 1: communication error
inline constexpr std::uint16_t kNmtStartup = 0x1F80;
inline constexpr std::uint16_t kArmFault = 0x2000;      // ArmFault, 0 none
inline constexpr std::uint16_t kControlSteps = 0x2001;  // control steps run
inline constexpr std::uint16_t kOverruns = 0x2002;      // steps begun after the next SYNC was due
inline constexpr std::uint16_t kStaleSteps = 0x2003;    // steps without every joint's feedback
inline constexpr std::uint16_t kJointCount = 0x2004;    // joint boards on the bus
inline constexpr std::uint16_t kCommandCobId = 0x2005;  // the shared command PDO's COB-ID
inline constexpr std::uint16_t kBootError = 0x2006;     // the first board boot error
inline constexpr std::uint16_t kConfigureBoards = 0x2007;  // 1: PDO configuration at boot
// CiA 302 expected identities, sub-index = node-ID: 0x1F84 device type, 0x1F85 vendor,
// 0x1F86 product code, 0x1F87 revision, 0x1F88 serial number.
inline constexpr std::uint16_t kDeviceTypeIdentification = 0x1F84;
inline constexpr std::uint16_t kBootTime = 0x1F89;  // ms
// No standardised device profile (CiA 301 7.5.2.1: 0x0000 in the low word).
inline constexpr std::uint32_t kDeviceTypeNoProfile = 0x00000000;
inline constexpr std::uint32_t kSyncProducer = 1U << 30U;  // 0x1005 bit 30: generates SYNC
inline constexpr std::uint32_t kNmtMaster = 0x00000001;    // 0x1F80 bit 0 (CiA 302)
}  // namespace acod

namespace acentry {
using protocol::OdKey;
using protocol::OdTextKey;
inline constexpr OdKey<std::uint32_t> kDeviceType{acod::kDeviceType};
inline constexpr OdKey<std::uint8_t> kErrorRegister{acod::kErrorRegister};
inline constexpr OdKey<std::uint8_t> kErrorCount{acod::kPreDefinedErrors, 0};
constexpr OdKey<std::uint32_t> error_history(std::uint8_t k) {
  return OdKey<std::uint32_t>{acod::kPreDefinedErrors, k};
}
inline constexpr OdKey<std::uint32_t> kSyncCobId{acod::kCobIdSync};
inline constexpr OdKey<std::uint32_t> kCyclePeriod{acod::kCyclePeriod};
inline constexpr OdTextKey kDeviceName{acod::kDeviceName};
inline constexpr OdTextKey kSoftwareVersion{acod::kSoftwareVersion};
inline constexpr OdKey<std::uint32_t> kEmcyCobId{acod::kCobIdEmcy};
inline constexpr OdKey<std::uint8_t> kConsumerEntries{acod::kConsumerHeartbeat, 0};
constexpr OdKey<std::uint32_t> consumer_heartbeat(std::uint8_t k) {
  return OdKey<std::uint32_t>{acod::kConsumerHeartbeat, k};
}
inline constexpr OdKey<std::uint16_t> kProducerHeartbeat{acod::kProducerHeartbeat};
inline constexpr OdKey<std::uint8_t> kIdentityEntries{acod::kIdentity, 0};
inline constexpr OdKey<std::uint32_t> kVendorId{acod::kIdentity, 1};
inline constexpr OdKey<std::uint32_t> kProductCode{acod::kIdentity, 2};
inline constexpr OdKey<std::uint32_t> kRevisionNumber{acod::kIdentity, 3};
inline constexpr OdKey<std::uint32_t> kSerialNumber{acod::kIdentity, 4};
inline constexpr OdKey<std::uint8_t> kErrorBehaviourEntries{acod::kErrorBehaviour, 0};
inline constexpr OdKey<std::uint8_t> kCommunicationError{acod::kErrorBehaviour, 1};
inline constexpr OdKey<std::uint32_t> kNmtStartup{acod::kNmtStartup};
inline constexpr OdKey<std::uint8_t> kArmFault{acod::kArmFault};
inline constexpr OdKey<std::uint32_t> kControlSteps{acod::kControlSteps};
inline constexpr OdKey<std::uint32_t> kOverruns{acod::kOverruns};
inline constexpr OdKey<std::uint32_t> kStaleSteps{acod::kStaleSteps};
inline constexpr OdKey<std::uint8_t> kJointCount{acod::kJointCount};
inline constexpr OdKey<std::uint32_t> kCommandCobId{acod::kCommandCobId};
inline constexpr OdKey<std::uint8_t> kBootErrorEntries{acod::kBootError, 0};
inline constexpr OdKey<std::uint8_t> kBootErrorNode{acod::kBootError, 1};
inline constexpr OdKey<std::uint8_t> kBootErrorCode{acod::kBootError, 2};
inline constexpr OdKey<std::uint32_t> kBootErrorObject{acod::kBootError, 3};  // index<<16|sub<<8
inline constexpr OdKey<std::uint32_t> kBootErrorExpected{acod::kBootError, 4};
inline constexpr OdKey<std::uint32_t> kBootErrorRead{acod::kBootError, 5};
inline constexpr OdKey<std::uint32_t> kBootErrorAbort{acod::kBootError, 6};
inline constexpr OdKey<std::uint8_t> kConfigureBoards{acod::kConfigureBoards};
inline constexpr OdKey<std::uint32_t> kBootTime{acod::kBootTime};
// Check c (0 device type .. 4 serial number) of the board with node-ID `node` (0: sub 0).
constexpr OdKey<std::uint32_t> identity_check(std::size_t c, std::uint8_t node) {
  return OdKey<std::uint32_t>{static_cast<std::uint16_t>(acod::kDeviceTypeIdentification + c),
                              node};
}
constexpr OdKey<std::uint8_t> identity_check_entries(std::size_t c) {
  return OdKey<std::uint8_t>{static_cast<std::uint16_t>(acod::kDeviceTypeIdentification + c), 0};
}
}  // namespace acentry

// What the table needs of an arm controller's configuration (the defaults: the bundled
// Omni arm, node-ID 1, three boards 0x11-0x13 at 1 kHz).
struct ArmControllerTable {
  std::uint32_t vendor_id = 0x00000000;     // unregistered
  std::uint32_t product_code = 0x414E5441;  // "ANTA"
  std::uint32_t revision = 0x00010000;
  std::uint32_t serial = 0;
  std::uint32_t period_us = 1000;
  std::uint16_t heartbeat_ms = 100;
  std::uint16_t joint_heartbeat_timeout_ms = 250;
  std::uint8_t joints = 3;
  std::array<std::uint8_t, kArmMaxJoints> joint_nodes{0x11, 0x12, 0x13};
  std::array<BoardIdentity, kArmMaxJoints> identity{};
  bool configure_boards = true;
  std::uint8_t communication_error = 1;  // 0x1029:01: no state change
  std::uint32_t boot_time_ms = 5000;
};

inline constexpr std::size_t kIdentityChecks = 5;  // 0x1F84-0x1F88

constexpr std::uint32_t identity_value(const BoardIdentity& i, std::size_t c) {
  switch (c) {
    case 0:
      return i.device_type;
    case 1:
      return i.vendor_id;
    case 2:
      return i.product_code;
    case 3:
      return i.revision;
    default:
      return i.serial;
  }
}

// The CiA 302 identity arrays: one entry per configured board, at its node-ID.
template <typename Row>
constexpr void arm_controller_identity_objects(const ArmControllerTable& v, Row&& row) {
  using enum protocol::OdAccess;
  using protocol::OdObject;
  constexpr std::array<const char*, kIdentityChecks> kObjects{
      "Device type identification", "Vendor identification", "Product code", "Revision number",
      "Serial number"};
  constexpr std::array<std::array<const char*, kArmMaxJoints>, kIdentityChecks> kNames{{
      {"Device type, joint 1", "Device type, joint 2", "Device type, joint 3"},
      {"Vendor-ID, joint 1", "Vendor-ID, joint 2", "Vendor-ID, joint 3"},
      {"Product code, joint 1", "Product code, joint 2", "Product code, joint 3"},
      {"Revision number, joint 1", "Revision number, joint 2", "Revision number, joint 3"},
      {"Serial number, joint 1", "Serial number, joint 2", "Serial number, joint 3"},
  }};
  std::uint8_t highest = 0;
  for (std::size_t k = 0; k < v.joints && k < kArmMaxJoints; ++k) {
    highest = v.joint_nodes[k] > highest ? v.joint_nodes[k] : highest;
  }
  for (std::size_t c = 0; c < kIdentityChecks; ++c) {
    row.object(kObjects[c], static_cast<std::uint16_t>(acod::kDeviceTypeIdentification + c),
               OdObject::kArray);
    row("Highest sub-index supported", acentry::identity_check_entries(c), kConst, highest, highest,
        highest);
    for (std::size_t k = 0; k < v.joints && k < kArmMaxJoints; ++k) {
      row(kNames[c][k], acentry::identity_check(c, v.joint_nodes[k]), kReadOnly,
          identity_value(v.identity[k], c));
    }
  }
}

// 0x1016:k, consumer heartbeat time: node-ID in bits 16-23, time in ms in bits 0-15.
constexpr std::uint32_t consumer_heartbeat_value(const ArmControllerTable& v, std::size_t k) {
  return k < v.joints
             ? (static_cast<std::uint32_t>(v.joint_nodes[k]) << 16U) | v.joint_heartbeat_timeout_ms
             : 0U;
}

template <typename Row>
constexpr void arm_controller_objects(const ArmControllerTable& v, std::uint8_t node_id,
                                      Row&& row) {
  using enum protocol::OdAccess;
  using protocol::OdObject;
  using protocol::od_flag::kNodeRelative;
  const std::uint32_t node = node_id;
  row("Device type", acentry::kDeviceType, kConst, acod::kDeviceTypeNoProfile);
  row("Error register", acentry::kErrorRegister, kReadOnly, 0);
  row.object("Pre-defined error field", acod::kPreDefinedErrors, OdObject::kArray);
  row("Number of errors", acentry::kErrorCount, kReadWrite, 0, kArmErrorHistoryLength, 0);
  row("Standard error field 1", acentry::error_history(1), kReadOnly, 0);
  row("Standard error field 2", acentry::error_history(2), kReadOnly, 0);
  row("Standard error field 3", acentry::error_history(3), kReadOnly, 0);
  row("Standard error field 4", acentry::error_history(4), kReadOnly, 0);
  row("COB-ID SYNC", acentry::kSyncCobId, kReadOnly, acod::kSyncProducer | protocol::kCobSync);
  row("Communication cycle period", acentry::kCyclePeriod, kReadOnly, v.period_us);
  row("Manufacturer device name", acentry::kDeviceName, "antsm arm controller");
  row("Manufacturer software version", acentry::kSoftwareVersion, kFirmwareVersion);
  row("COB-ID EMCY", acentry::kEmcyCobId, kReadOnly, protocol::kCobEmcy + node, kNodeRelative);
  row.object("Consumer heartbeat time", acod::kConsumerHeartbeat, OdObject::kArray);
  row("Highest sub-index supported", acentry::kConsumerEntries, kConst, kArmMaxJoints,
      kArmMaxJoints, kArmMaxJoints);
  row("Consumer heartbeat time 1", acentry::consumer_heartbeat(1), kReadOnly,
      consumer_heartbeat_value(v, 0));
  row("Consumer heartbeat time 2", acentry::consumer_heartbeat(2), kReadOnly,
      consumer_heartbeat_value(v, 1));
  row("Consumer heartbeat time 3", acentry::consumer_heartbeat(3), kReadOnly,
      consumer_heartbeat_value(v, 2));
  row("Producer heartbeat time", acentry::kProducerHeartbeat, kReadOnly, v.heartbeat_ms);
  row.object("Identity object", acod::kIdentity, OdObject::kRecord);
  row("Highest sub-index supported", acentry::kIdentityEntries, kConst, 4, 4, 4);
  row("Vendor-ID", acentry::kVendorId, kReadOnly, v.vendor_id);
  row("Product code", acentry::kProductCode, kReadOnly, v.product_code);
  row("Revision number", acentry::kRevisionNumber, kReadOnly, v.revision);
  row("Serial number", acentry::kSerialNumber, kReadOnly, v.serial);
  row.object("Error behaviour", acod::kErrorBehaviour, OdObject::kArray);
  row("Highest sub-index supported", acentry::kErrorBehaviourEntries, kConst, 1, 1, 1);
  row("Communication error", acentry::kCommunicationError, kReadOnly, 0, 2, v.communication_error);
  arm_controller_identity_objects(v, row);
  row("NMT startup", acentry::kNmtStartup, kConst, acod::kNmtMaster);
  row("Boot time (ms)", acentry::kBootTime, kReadOnly, v.boot_time_ms);
  row("Arm fault (0 none)", acentry::kArmFault, kReadOnly, 0, kLastArmFault, 0);
  row("Control steps", acentry::kControlSteps, kReadOnly, 0);
  row("Loop overruns", acentry::kOverruns, kReadOnly, 0);
  row("Stale-feedback steps", acentry::kStaleSteps, kReadOnly, 0);
  row("Joint boards", acentry::kJointCount, kConst, 1, kArmMaxJoints, v.joints);
  row("COB-ID of the shared command PDO", acentry::kCommandCobId, kConst,
      protocol::kCobRpdo1 + node, kNodeRelative);
  row.object("Board boot error", acod::kBootError, OdObject::kRecord);
  row("Highest sub-index supported", acentry::kBootErrorEntries, kConst, 6, 6, 6);
  row("Node-ID (0 none)", acentry::kBootErrorNode, kReadOnly, 0);
  row("CiA 302-2 error code (ASCII)", acentry::kBootErrorCode, kReadOnly, 0);
  row("Object (index, sub-index)", acentry::kBootErrorObject, kReadOnly, 0);
  row("Expected value", acentry::kBootErrorExpected, kReadOnly, 0);
  row("Value read", acentry::kBootErrorRead, kReadOnly, 0);
  row("SDO abort code", acentry::kBootErrorAbort, kReadOnly, 0);
  row("Configure boards at boot", acentry::kConfigureBoards, kConst, 0, 1,
      v.configure_boards ? 1 : 0);
}

inline constexpr std::uint8_t kArmTableNodeId = 1;

inline constexpr std::size_t kArmControllerRows = protocol::od_row_count(
    [](auto&& rows) { arm_controller_objects(ArmControllerTable{}, kArmTableNodeId, rows); });

// The table as an array (for a generator and the checks below), for the bundled arm's
// three boards: the controller builds its dictionary from the rows.
constexpr std::array<protocol::OdRow, kArmControllerRows> arm_controller_table(
    const ArmControllerTable& v = {}, std::uint8_t node_id = kArmTableNodeId) {
  return protocol::od_row_array<kArmControllerRows>(
      [&](auto&& rows) { arm_controller_objects(v, node_id, rows); });
}
static_assert(protocol::od_table_valid(arm_controller_table()));
static_assert(protocol::od_entry_count(arm_controller_table()) <= kArmControllerObjects);

// Sealed: the controller publishes its diagnostics through slots found once. The table fits
// (asserted above), so only a bad node-ID could leave it incomplete: then every read is 0.
inline ArmControllerDictionary sealed_arm_controller_dictionary(const ArmControllerTable& v,
                                                                std::uint8_t node_id) {
  ArmControllerDictionary d;
  arm_controller_objects(v, node_id, protocol::OdRows{[&](const protocol::OdRow& r) {
                           if (!r.header) {
                             d.add(r.entry, r.text);
                           }
                         }});
  d.seal();
  return d;
}

// Where the controller's published diagnostics sit in its sealed dictionary.
struct ArmControllerSlots {
  protocol::OdSlot<std::uint8_t> error_register;
  protocol::OdSlot<std::uint8_t> error_count;
  std::array<protocol::OdSlot<std::uint32_t>, kArmErrorHistoryLength> error_history{};
  protocol::OdSlot<std::uint8_t> fault;
  protocol::OdSlot<std::uint32_t> control_steps;
  protocol::OdSlot<std::uint32_t> overruns;
  protocol::OdSlot<std::uint32_t> stale_steps;
  protocol::OdSlot<std::uint8_t> boot_node;
  protocol::OdSlot<std::uint8_t> boot_code;
  protocol::OdSlot<std::uint32_t> boot_object;
  protocol::OdSlot<std::uint32_t> boot_expected;
  protocol::OdSlot<std::uint32_t> boot_read;
  protocol::OdSlot<std::uint32_t> boot_abort;
};

// A board's boot error into 0x2006.
inline void publish_boot_error(ArmControllerDictionary& d, const ArmControllerSlots& s,
                               const BootError& e) {
  d.publish(s.boot_node, e.node);
  d.publish(s.boot_code, static_cast<std::uint8_t>(e.code));
  d.publish(s.boot_object, (std::uint32_t{e.index} << 16U) | (std::uint32_t{e.sub} << 8U));
  d.publish(s.boot_expected, e.expected);
  d.publish(s.boot_read, e.read);
  d.publish(s.boot_abort, e.abort_code);
}

inline ArmControllerSlots find_arm_controller_slots(const ArmControllerDictionary& d) {
  ArmControllerSlots s;
  s.error_register = d.slot(acentry::kErrorRegister);
  s.error_count = d.slot(acentry::kErrorCount);
  for (std::uint8_t k = 0; k < kArmErrorHistoryLength; ++k) {
    s.error_history[k] = d.slot(acentry::error_history(static_cast<std::uint8_t>(k + 1)));
  }
  s.fault = d.slot(acentry::kArmFault);
  s.control_steps = d.slot(acentry::kControlSteps);
  s.overruns = d.slot(acentry::kOverruns);
  s.stale_steps = d.slot(acentry::kStaleSteps);
  s.boot_node = d.slot(acentry::kBootErrorNode);
  s.boot_code = d.slot(acentry::kBootErrorCode);
  s.boot_object = d.slot(acentry::kBootErrorObject);
  s.boot_expected = d.slot(acentry::kBootErrorExpected);
  s.boot_read = d.slot(acentry::kBootErrorRead);
  s.boot_abort = d.slot(acentry::kBootErrorAbort);
  return s;
}

// A client's say: the error history's rules (error_history.hpp); everything else is
// read-only or const.
struct ArmControllerAccess {
  ArmControllerDictionary* od;
  const ArmControllerSlots* slots;
  protocol::OdResult may_read(const protocol::OdEntry& e) const {
    return protocol::error_history_may_read(e, od->get(slots->error_count));
  }
  static protocol::OdResult may_write(const protocol::OdEntry& e, std::int64_t v) {
    return protocol::error_history_may_write(e, v);
  }
  void written(const protocol::OdEntry& e) const {
    if (e.index == acod::kPreDefinedErrors) {
      protocol::clear_errors(*od, slots->error_history);
    }
  }
};

}  // namespace antsm::node
