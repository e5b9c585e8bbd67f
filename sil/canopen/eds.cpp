#include "sil/canopen/eds.hpp"

#include "firmware/node/arm_controller_dictionary.hpp"
#include "firmware/node/joint_board_dictionary.hpp"
#include "sil/common/hex.hpp"

#include <map>
#include <stdexcept>

namespace antsm::sil {
namespace {

using protocol::OdAccess;
using protocol::OdEntry;
using protocol::OdRow;
using protocol::OdType;

std::string hex(std::uint64_t v, std::size_t digits) {
  return "0x" + hex_digits(v, digits);
}

// CiA 301 Table 44 data type indices.
std::uint16_t data_type(OdType t) {
  switch (t) {
    case OdType::kI8:
      return 0x0002;
    case OdType::kI16:
      return 0x0003;
    case OdType::kI32:
      return 0x0004;
    case OdType::kU8:
      return 0x0005;
    case OdType::kU16:
      return 0x0006;
    case OdType::kU32:
      return 0x0007;
    case OdType::kVisibleString:
      return 0x0009;
  }
  return 0;
}

const char* type_name(OdType t) {
  switch (t) {
    case OdType::kI8:
      return "INTEGER8";
    case OdType::kI16:
      return "INTEGER16";
    case OdType::kI32:
      return "INTEGER32";
    case OdType::kU8:
      return "UNSIGNED8";
    case OdType::kU16:
      return "UNSIGNED16";
    case OdType::kU32:
      return "UNSIGNED32";
    case OdType::kVisibleString:
      return "VISIBLE_STRING";
  }
  return "";
}

const char* access_name(OdAccess a) {
  switch (a) {
    case OdAccess::kReadOnly:
      return "ro";
    case OdAccess::kReadWrite:
      return "rw";
    case OdAccess::kWriteOnly:
      return "wo";
    case OdAccess::kConst:
      return "const";
  }
  return "";
}

// Signed values in decimal, UNSIGNED32 in hex (COB-IDs, mappings, identity), others decimal.
std::string number(OdType t, std::int64_t v) {
  if (t == OdType::kU32) {
    return hex(static_cast<std::uint64_t>(v), 8);
  }
  return std::to_string(v);
}

std::string default_value(const EdsDevice& d, const OdRow& r) {
  if (r.entry.type == OdType::kVisibleString) {
    return r.text;
  }
  if ((r.entry.flags & protocol::od_flag::kNodeRelative) != 0) {
    const std::int64_t base = r.entry.value - d.table_node_id;
    return "$NODEID+" + hex(static_cast<std::uint64_t>(base), 1);
  }
  return number(r.entry.type, r.entry.value);
}

bool full_range(const OdEntry& e) {
  return e.min == protocol::od_type_min(e.type) && e.max == protocol::od_type_max(e.type);
}

std::string index_key(std::uint16_t index) {
  return hex_digits(index, 4);
}

void var_section(std::string& s, const EdsDevice& d, const std::string& key, const OdRow& r) {
  const OdEntry& e = r.entry;
  s += "[" + key + "]\n";
  s += "ParameterName=" + std::string(r.name) + "\n";
  s += "ObjectType=0x7\n";
  s += "DataType=" + hex(data_type(e.type), 4) + "\n";
  s += "AccessType=" + std::string(access_name(e.access)) + "\n";
  if (e.type != OdType::kVisibleString && !full_range(e)) {
    s += "LowLimit=" + number(e.type, e.min) + "\n";
    s += "HighLimit=" + number(e.type, e.max) + "\n";
  }
  s += "DefaultValue=" + default_value(d, r) + "\n";
  s += "PDOMapping=" + std::string((e.flags & protocol::od_flag::kPdoMappable) != 0 ? "1" : "0") +
       "\n\n";
}

// The rows of each index, in table order, with its header if it has one.
struct Object {
  const OdRow* header = nullptr;
  std::vector<const OdRow*> entries;
};

std::map<std::uint16_t, Object> objects_of(std::span<const OdRow> rows) {
  std::map<std::uint16_t, Object> objects;
  for (const OdRow& r : rows) {
    Object& o = objects[r.entry.index];
    if (r.header) {
      o.header = &r;
    } else {
      o.entries.push_back(&r);
    }
  }
  return objects;
}

void object_sections(std::string& s, const EdsDevice& d, std::uint16_t index, const Object& o) {
  if (o.header == nullptr) {
    var_section(s, d, index_key(index), *o.entries.front());
    return;
  }
  s += "[" + index_key(index) + "]\n";
  s += "ParameterName=" + std::string(o.header->name) + "\n";
  s += "ObjectType=" + hex(static_cast<unsigned>(o.header->object), 1) + "\n";
  s += "SubNumber=" + std::to_string(o.entries.size()) + "\n\n";
  for (const OdRow* r : o.entries) {
    var_section(s, d, index_key(index) + "sub" + hex_digits(r->entry.sub, 1), *r);
  }
}

void object_list(std::string& s, const char* section, const std::vector<std::uint16_t>& indices) {
  s += "[" + std::string(section) + "]\n";
  s += "SupportedObjects=" + std::to_string(indices.size()) + "\n";
  for (std::size_t k = 0; k < indices.size(); ++k) {
    s += std::to_string(k + 1) + "=" + hex(indices[k], 4) + "\n";
  }
  s += "\n";
}

bool mandatory(std::uint16_t index) {
  return index == 0x1000 || index == 0x1001 || index == 0x1018;
}
bool manufacturer(std::uint16_t index) {
  return index >= 0x2000 && index <= 0x5FFF;
}

}  // namespace

std::string eds_text(const EdsDevice& d, std::span<const OdRow> rows) {
  const auto objects = objects_of(rows);
  std::string s;
  s += "[FileInfo]\n";
  s += "FileName=" + d.file_name + "\n";
  s += "FileVersion=1\nFileRevision=0\nEDSVersion=4.0\n";
  s += "Description=" + d.description + "\n";
  s += "CreationTime=12:00AM\nCreationDate=" + d.created + "\nCreatedBy=antsm eds\n";
  s += "ModificationTime=12:00AM\nModificationDate=" + d.created + "\nModifiedBy=antsm eds\n\n";
  s += "[DeviceInfo]\n";
  s += "VendorName=" + d.vendor_name + "\n";
  s += "VendorNumber=" + hex(d.vendor_number, 8) + "\n";
  s += "ProductName=" + d.product_name + "\n";
  s += "ProductNumber=" + hex(d.product_number, 8) + "\n";
  s += "RevisionNumber=" + hex(d.revision_number, 8) + "\n";
  s += "OrderCode=\n";
  for (const char* rate : {"10", "20", "50", "125", "250", "500", "800"}) {
    s += "BaudRate_" + std::string(rate) + "=0\n";
  }
  s += "BaudRate_1000=1\n";
  s += "SimpleBootUpMaster=0\nSimpleBootUpSlave=1\n";
  // Byte granularity: the mapping records are writable, within the layouts of [Comments].
  s += "Granularity=8\nDynamicChannelsSupported=0\nGroupMessaging=0\n";
  s += "NrOfRXPDO=" + std::to_string(d.rx_pdos) + "\n";
  s += "NrOfTXPDO=" + std::to_string(d.tx_pdos) + "\n";
  s += "LSS_Supported=0\n\n";
  s += "[DummyUsage]\nDummy0001=0\n";
  for (int k = 2; k <= 7; ++k) {
    s += "Dummy000" + std::to_string(k) + "=" + (d.rx_pdos > 0 ? "1" : "0") + "\n";
  }
  s += "\n[Comments]\nLines=" + std::to_string(d.comments.size()) + "\n";
  for (std::size_t k = 0; k < d.comments.size(); ++k) {
    s += "Line" + std::to_string(k + 1) + "=" + d.comments[k] + "\n";
  }
  s += "\n";
  std::vector<std::uint16_t> mand;
  std::vector<std::uint16_t> opt;
  std::vector<std::uint16_t> mfr;
  for (const auto& [index, o] : objects) {
    (mandatory(index) ? mand : (manufacturer(index) ? mfr : opt)).push_back(index);
  }
  for (const auto& [section, list] :
       {std::pair{"MandatoryObjects", &mand}, std::pair{"OptionalObjects", &opt},
        std::pair{"ManufacturerObjects", &mfr}}) {
    object_list(s, section, *list);
    for (std::uint16_t index : *list) {
      object_sections(s, d, index, objects.at(index));
    }
  }
  while (s.size() > 1 && s[s.size() - 1] == '\n' && s[s.size() - 2] == '\n') {
    s.pop_back();
  }
  return s;
}

std::string od_markdown_table(const EdsDevice& d, std::span<const OdRow> rows) {
  const auto objects = objects_of(rows);
  std::string s = "| Index | Sub | Name | Type | Access | Range | Default | PDO |\n";
  s += "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [index, o] : objects) {
    for (const OdRow* r : o.entries) {
      const OdEntry& e = r->entry;
      std::string name = r->name;
      if (o.header != nullptr) {
        name = std::string(o.header->name) + ": " + name;
      }
      std::string range = "-";
      if (e.type != OdType::kVisibleString && !full_range(e)) {
        range = number(e.type, e.min) + " .. " + number(e.type, e.max);
      }
      std::string def = default_value(d, *r);
      if (e.type == OdType::kVisibleString) {
        def = "\"" + def + "\"";
      }
      s += "| " + hex(index, 4) + " | " + std::to_string(e.sub) + " | " + name + " | " +
           type_name(e.type) + " | " + access_name(e.access) + " | " + range + " | " + def + " | " +
           ((e.flags & protocol::od_flag::kPdoMappable) != 0 ? "yes" : "") + " |\n";
    }
  }
  return s;
}

namespace {

EdsDevice joint_board_device() {
  const node::JointBoardDefaults v;
  EdsDevice d;
  d.file_name = "joint_board.eds";
  d.description = "antsm joint board: CiA 402 servo drive, cyclic synchronous torque";
  d.created = "12-22-2026";
  d.vendor_name = "antsm (unregistered vendor-ID)";
  d.vendor_number = v.vendor_id;
  d.product_name = "antsm joint board";
  d.product_number = v.product_code;
  d.revision_number = v.revision;
  d.table_node_id = node::kTableNodeId;
  d.rx_pdos = 1;
  d.tx_pdos = 1;
  d.comments = {
      "Generated by 'antsm eds joint-board' from firmware/node/joint_board_dictionary.hpp.",
      "Defaults: the Phantom Omni joint 1 of Table 3.4 (0.30 N m), 15000 increments/rev.",
      "RPDO1 (command, shared by the arm's boards): 3 INT16 torque slots in per mille of",
      "0x6076, this board's slot mapped to 0x6071 and the others to dummy 0x0003, then",
      "0x6040. TPDO1 (feedback): 0x6064, 0x2110 (INT16 velocity in mrad/s; 0x606C is",
      "readable by SDO but does not fit the frame with 0x6041), 0x6041.",
      "Only these layouts are accepted at 0x1600:0 / 0x1A00:0 (else abort 0x06040043);",
      "moving 0x6071 to another slot of 0x1600 sets 0x2124, and 0x2124 rewrites 0x1600",
      "(both only while RPDO1 is disabled). A valid TPDO1 COB-ID must have bit 30 set.",
      "0x1400:5 (event timer, ms) and 0x2120 (SYNC periods) are one command watchdog; a new",
      "0x1006 keeps the event timer. No SYNC for as long while enabled faults too (0x8100).",
      "Reset communication restores 0x1000-0x1FFF, reset node every object.",
      "0x1003:0 accepts only 0; 0x1029:1 defaults to 1 so the drive's own fault",
      "reaction 0x2121 acts after an RPDO timeout (CiA 301's default 0 would stop it).",
      "Hardware rating (built in, not an object): 0x6072 x 0x6076 never above the peak",
      "torque and 0x607D within the travel (else 0x06090031/32), 0x607D:1 <= 0x607D:2 and",
      "0x608F keeps 0x607D within the travel (else 0x06040043). 0x6071's range is",
      "+-0x6072. A command beyond 0x6072 or not 8 bytes is not applied and counts in",
      "0x2126; 0x2125 of them in a row fault the drive (EMCY 0x8200, or 0x8210 for length).",
      "Controlword bits 12-15: the master's alive counter. With 0x2127 = n > 0 a command",
      "is applied only if it moved 1..n steps, with 0x1007 > 0 only within that many us",
      "after SYNC; stale commands do not feed the watchdog. Statusword bits 14-15: the",
      "feedback's counter, one step per TPDO.",
  };
  return d;
}

EdsDevice arm_controller_device() {
  const node::ArmControllerTable v;
  EdsDevice d;
  d.file_name = "arm_controller.eds";
  d.description = "antsm arm controller: NMT master and SYNC producer of one arm's bus";
  d.created = "12-22-2026";
  d.vendor_name = "antsm (unregistered vendor-ID)";
  d.vendor_number = v.vendor_id;
  d.product_name = "antsm arm controller";
  d.product_number = v.product_code;
  d.revision_number = v.revision;
  d.table_node_id = node::kArmTableNodeId;
  d.comments = {
      "Generated by 'antsm eds arm-controller' from firmware/node/arm_controller_dictionary.hpp.",
      "Defaults: the bundled Omni arm, node-ID 1, joint boards 0x11-0x13 at 1 kHz.",
      "The NMT master and SYNC producer of its arm's bus (0x1F80 bit 0, 0x1005 bit 30). Its",
      "PDOs are fixed by the joint boards' layout (firmware/protocol/joint_pdo.hpp): it sends",
      "the shared command PDO on 0x2005 and receives each board's feedback TPDO; they have",
      "no configurable records here, hence NrOfRXPDO = NrOfTXPDO = 0.",
      "Its configuration is set when it is built (ArmControllerConfig): read-only over SDO.",
      "CiA 302 boot of each board before NMT start (firmware/node/arm_boot.hpp): 0x1000 and",
      "0x1018:01-04 against 0x1F84-0x1F88 (sub-index = the board's node-ID, 0 = not",
      "compared), 0x6076 and 0x608F against its ratings, and with 0x2007 = 1 the boards' PDO",
      "configuration written; the first failure is kept in 0x2006 (error letter of CiA 302-2).",
      "0x1029:1 on a communication error: 1 stay operational, 0 pre-operational (no command",
      "PDO), 2 stopped (heartbeat only); reset() makes it operational again.",
      "0x1003:0 accepts only 0. 0x2000 is the latched ArmFault (firmware/node/arm_fault.hpp),",
      "each also sent as EMCY: 0xFF01 joint EMCY, 0xFF02 joint fault state, 0x8130 heartbeat",
      "lost or joint rebooted, 0x8250 stale feedback, 0x6100 non-finite command, 0xFF03 board",
      "boot failed; 0x0000 on reset.",
  };
  return d;
}

}  // namespace

std::vector<std::string> eds_device_names() {
  return {"joint-board", "arm-controller"};
}

std::string device_eds(const std::string& name) {
  if (name == "joint-board") {
    const auto rows = node::joint_board_table();
    return eds_text(joint_board_device(), rows);
  }
  if (name == "arm-controller") {
    const auto rows = node::arm_controller_table();
    return eds_text(arm_controller_device(), rows);
  }
  throw std::invalid_argument("unknown device '" + name +
                              "': expected joint-board or arm-controller");
}

std::string device_markdown(const std::string& name) {
  if (name == "joint-board") {
    const auto rows = node::joint_board_table();
    return od_markdown_table(joint_board_device(), rows);
  }
  if (name == "arm-controller") {
    const auto rows = node::arm_controller_table();
    return od_markdown_table(arm_controller_device(), rows);
  }
  throw std::invalid_argument("unknown device '" + name +
                              "': expected joint-board or arm-controller");
}

}  // namespace antsm::sil
