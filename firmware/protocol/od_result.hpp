// What a read or write of an object-dictionary entry came to, and the one place where that
// becomes a CiA 301 SDO abort code (Table 22), as CANopenNode's ODR_t and OD_getSDOabCode:
// the dictionary decides, the SDO server only reports, so no second mapping can drift.
#pragma once

#include <cstdint>

namespace antsm::protocol {

namespace sdo_abort {
inline constexpr std::uint32_t kToggleBit = 0x05030000;
inline constexpr std::uint32_t kTimeout = 0x05040000;
inline constexpr std::uint32_t kCommandSpecifier = 0x05040001;
inline constexpr std::uint32_t kUnsupportedAccess = 0x06010000;
inline constexpr std::uint32_t kWriteOnly = 0x06010001;  // attempt to read a write-only
inline constexpr std::uint32_t kReadOnly = 0x06010002;   // attempt to write a read-only
inline constexpr std::uint32_t kNoObject = 0x06020000;
inline constexpr std::uint32_t kCannotMap = 0x06040041;       // object cannot be mapped
inline constexpr std::uint32_t kPdoTooLong = 0x06040042;      // mapped objects exceed the PDO
inline constexpr std::uint32_t kIncompatible = 0x06040043;    // general parameter incompatibility
inline constexpr std::uint32_t kLengthMismatch = 0x06070010;  // or data type mismatch
inline constexpr std::uint32_t kLengthTooHigh = 0x06070012;
inline constexpr std::uint32_t kLengthTooLow = 0x06070013;
inline constexpr std::uint32_t kNoSubIndex = 0x06090011;
inline constexpr std::uint32_t kValueRange = 0x06090030;  // invalid value for parameter
inline constexpr std::uint32_t kValueTooHigh = 0x06090031;
inline constexpr std::uint32_t kValueTooLow = 0x06090032;
inline constexpr std::uint32_t kDeviceState = 0x08000022;
inline constexpr std::uint32_t kNoData = 0x08000024;  // no data available
}  // namespace sdo_abort

enum class OdResult : std::uint8_t {
  kOk,
  kNoObject,       // no entry with this index
  kNoSubIndex,     // the index exists, this sub-index does not
  kWriteOnly,      // read of a write-only entry
  kReadOnly,       // write of a read-only or const entry
  kLengthTooHigh,  // the size a client indicated exceeds the entry's
  kLengthTooLow,
  kValueTooHigh,  // outside the entry's range
  kValueTooLow,
  kDeviceState,        // the node refuses the write in its present state
  kTypeMismatch,       // a typed write of another type than the entry's
  kUnsupportedAccess,  // not now, in this order (a PDO mapping while it is in use)
  kInvalidValue,       // in range, but not a value this parameter can take
  kCannotMap,          // a mapping names an object that cannot be mapped
  kPdoTooLong,         // the mapped objects exceed the PDO's 64 bits
  kIncompatible,       // consistent alone, not with the other parameters
  kNoData,             // nothing to read (an empty error history's entries)
};

constexpr std::uint32_t sdo_abort_code(OdResult r) {
  switch (r) {
    case OdResult::kOk:
      return 0;
    case OdResult::kNoObject:
      return sdo_abort::kNoObject;
    case OdResult::kNoSubIndex:
      return sdo_abort::kNoSubIndex;
    case OdResult::kWriteOnly:
      return sdo_abort::kWriteOnly;
    case OdResult::kReadOnly:
      return sdo_abort::kReadOnly;
    case OdResult::kLengthTooHigh:
      return sdo_abort::kLengthTooHigh;
    case OdResult::kLengthTooLow:
      return sdo_abort::kLengthTooLow;
    case OdResult::kValueTooHigh:
      return sdo_abort::kValueTooHigh;
    case OdResult::kValueTooLow:
      return sdo_abort::kValueTooLow;
    case OdResult::kDeviceState:
      return sdo_abort::kDeviceState;
    case OdResult::kTypeMismatch:
      return sdo_abort::kLengthMismatch;
    case OdResult::kUnsupportedAccess:
      return sdo_abort::kUnsupportedAccess;
    case OdResult::kInvalidValue:
      return sdo_abort::kValueRange;
    case OdResult::kCannotMap:
      return sdo_abort::kCannotMap;
    case OdResult::kPdoTooLong:
      return sdo_abort::kPdoTooLong;
    case OdResult::kIncompatible:
      return sdo_abort::kIncompatible;
    case OdResult::kNoData:
      return sdo_abort::kNoData;
  }
  return sdo_abort::kUnsupportedAccess;  // unreachable: every result is mapped above
}

}  // namespace antsm::protocol
