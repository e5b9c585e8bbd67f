// What an object-dictionary entry is (CiA 301 §7.4): index, sub-index, data type
// (1, 2 or 4 bytes, signed or unsigned, or a constant visible string), access, allowed
// range, value and flags (PDO-mappable; a default relative to the node-ID); its bytes on
// the wire; and the two typed descriptions built on it:
//  - OdKey<T>: an entry's index and sub-index with the C++ type of its value, so a node reads
//    a T (ObjectDictionary::get(key)) instead of casting an int64_t at each use;
//  - OdRows / OdRow: a device's one table of objects (name, key, access, limits, default),
//    which builds its dictionary and is what a generator reads for the EDS (CiA 306) and
//    the README table. A row takes its type from its key, so a row and the key a node
//    reads it with cannot disagree. A table also names its ARRAY and RECORD objects
//    (header rows), which the EDS needs and the dictionary does not.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>
#include <type_traits>

namespace antsm::protocol {

// kVisibleString: a constant text (0x1008, 0x100A), read by segmented SDO upload.
enum class OdType : std::uint8_t { kU8, kU16, kU32, kI8, kI16, kI32, kVisibleString };
enum class OdAccess : std::uint8_t { kReadOnly, kReadWrite, kWriteOnly, kConst };
// CiA 301 object codes of a table's objects (the EDS ObjectType; NULL is no object).
enum class OdObject : std::uint8_t { kNull = 0x0, kVar = 0x7, kArray = 0x8, kRecord = 0x9 };

namespace od_flag {
inline constexpr std::uint8_t kPdoMappable = 0x01;
// The default is the node-ID plus a base (COB-IDs): the EDS writes it as $NODEID+base.
inline constexpr std::uint8_t kNodeRelative = 0x02;
}  // namespace od_flag

// The longest text an entry may hold: what the SDO server's transfer buffer takes.
inline constexpr std::size_t kOdMaxTextBytes = 32;

constexpr std::size_t od_size(OdType t) {
  switch (t) {
    case OdType::kU8:
    case OdType::kI8:
      return 1;
    case OdType::kU16:
    case OdType::kI16:
      return 2;
    case OdType::kU32:
    case OdType::kI32:
      return 4;
    case OdType::kVisibleString:
      return 0;  // its length is the text's
  }
  return 4;
}

constexpr bool od_signed(OdType t) {
  return t == OdType::kI8 || t == OdType::kI16 || t == OdType::kI32;
}

struct OdEntry {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  OdType type = OdType::kU8;
  OdAccess access = OdAccess::kReadOnly;
  std::int64_t min = 0;
  std::int64_t max = 0;
  std::int64_t value = 0;  // a visible string: 0 (the text is kept beside the entries)
  std::uint8_t flags = 0;  // od_flag
};

// Raw little-endian bytes <-> value of a type (sign-extended for the signed types).
constexpr std::int64_t od_from_raw(OdType t, std::uint32_t raw) {
  switch (t) {
    case OdType::kI8:
      return static_cast<std::int8_t>(static_cast<std::uint8_t>(raw & 0xFFU));
    case OdType::kI16:
      return static_cast<std::int16_t>(static_cast<std::uint16_t>(raw & 0xFFFFU));
    case OdType::kI32:
      return static_cast<std::int32_t>(raw);
    case OdType::kU8:
      return raw & 0xFFU;
    case OdType::kU16:
      return raw & 0xFFFFU;
    case OdType::kU32:
      return raw;
    case OdType::kVisibleString:
      return 0;
  }
  return raw;
}

constexpr std::uint32_t od_to_raw(OdType t, std::int64_t v) {
  const auto bits = static_cast<std::uint64_t>(v);
  switch (od_size(t)) {
    case 0:
      return 0;
    case 1:
      return static_cast<std::uint32_t>(bits & 0xFFU);
    case 2:
      return static_cast<std::uint32_t>(bits & 0xFFFFU);
    default:
      return static_cast<std::uint32_t>(bits & 0xFFFFFFFFU);
  }
}

// The C++ types an entry can hold, one per OdType.
template <typename T>
concept OdValue = std::same_as<T, std::uint8_t> || std::same_as<T, std::uint16_t> ||
    std::same_as<T, std::uint32_t> || std::same_as<T, std::int8_t> ||
    std::same_as<T, std::int16_t> || std::same_as<T, std::int32_t>;

template <OdValue T>
constexpr OdType od_type_of() {
  if constexpr (std::same_as<T, std::uint8_t>) {
    return OdType::kU8;
  } else if constexpr (std::same_as<T, std::uint16_t>) {
    return OdType::kU16;
  } else if constexpr (std::same_as<T, std::uint32_t>) {
    return OdType::kU32;
  } else if constexpr (std::same_as<T, std::int8_t>) {
    return OdType::kI8;
  } else if constexpr (std::same_as<T, std::int16_t>) {
    return OdType::kI16;
  } else {
    return OdType::kI32;
  }
}

// The values a type can hold (what a range must stay within; a text has none).
constexpr std::int64_t od_type_min(OdType t) {
  if (t == OdType::kVisibleString) {
    return 0;
  }
  return od_signed(t) ? -(std::int64_t{1} << (8U * od_size(t) - 1U)) : 0;
}
constexpr std::int64_t od_type_max(OdType t) {
  if (t == OdType::kVisibleString) {
    return 0;
  }
  return od_signed(t) ? (std::int64_t{1} << (8U * od_size(t) - 1U)) - 1
                      : (std::int64_t{1} << (8U * od_size(t))) - 1;
}

// An entry's index and sub-index with the C++ type of its value.
template <OdValue T>
struct OdKey {
  constexpr explicit OdKey(std::uint16_t i, std::uint8_t s = 0) : index(i), sub(s) {}
  std::uint16_t index;
  std::uint8_t sub;
};

// The key of a constant visible string.
struct OdTextKey {
  constexpr explicit OdTextKey(std::uint16_t i, std::uint8_t s = 0) : index(i), sub(s) {}
  std::uint16_t index;
  std::uint8_t sub;
};

// One row of a device's table: an entry, or (header) the name and object code of an ARRAY
// or RECORD whose sub-entries follow.
struct OdRow {
  const char* name = "";  // the EDS ParameterName
  OdEntry entry;
  const char* text = nullptr;  // a visible string's value
  bool header = false;
  OdObject object = OdObject::kVar;
};

// A device lists its objects once, as calls of a row function:
//   row(name, key, access, min, max, default)   or   row(name, key, access, default)
// (the second with the full range of the key's type; `min` and `max` are wider than the
// type so a range may come from set-up values). OdRows turns each call into an OdEntry,
// its type taken from the key, and hands it to f(name, entry): building a dictionary is one
// such f, collecting OdRows for a generator another. The builder never reads a name, so
// an optimised image need not carry them.
template <typename F>
struct OdRows {
  F f;
  template <OdValue T>
  constexpr void operator()(const char* name, OdKey<T> key, OdAccess access, std::int64_t min,
                            std::int64_t max, std::type_identity_t<T> value,
                            std::uint8_t flags = 0) {
    f(OdRow{name, OdEntry{key.index, key.sub, od_type_of<T>(), access, min, max, value, flags}});
  }
  template <OdValue T>
  constexpr void operator()(const char* name, OdKey<T> key, OdAccess access,
                            std::type_identity_t<T> value, std::uint8_t flags = 0) {
    (*this)(name, key, access, std::numeric_limits<T>::min(), std::numeric_limits<T>::max(), value,
            flags);
  }
  constexpr void operator()(const char* name, OdTextKey key, const char* text) {
    f(OdRow{name, OdEntry{key.index, key.sub, OdType::kVisibleString, OdAccess::kConst}, text});
  }
  // Names an ARRAY or RECORD; its sub-entries are the rows of its index.
  constexpr void object(const char* name, std::uint16_t index, OdObject kind) {
    f(OdRow{name, OdEntry{index, 0}, nullptr, true, kind});
  }
};
template <typename F>
OdRows(F) -> OdRows<F>;

constexpr std::size_t od_text_length(const char* text) {
  return text == nullptr ? 0 : std::string_view(text).size();
}

// A device's table is a function that hands each of its rows to an OdRows; `emit(rows)`
// calls it with `rows`. Its number of rows, its rows as an array (headers included, for a
// generator and the checks of a table; a device builds its dictionary from the rows), and
// how many of them are entries.
template <typename Emit>
constexpr std::size_t od_row_count(Emit emit) {
  std::size_t n = 0;
  emit(OdRows{[&n](const OdRow& /*r*/) { ++n; }});
  return n;
}
template <std::size_t N, typename Emit>
constexpr std::array<OdRow, N> od_row_array(Emit emit) {
  std::array<OdRow, N> rows{};
  std::size_t k = 0;
  emit(OdRows{[&](const OdRow& r) {
    if (k < N) {
      rows[k] = r;
    }
    ++k;
  }});
  return rows;
}
template <std::size_t N>
constexpr std::size_t od_entry_count(const std::array<OdRow, N>& rows) {
  std::size_t entries = 0;
  for (const OdRow& r : rows) {
    entries += r.header ? 0U : 1U;
  }
  return entries;
}

// A table a dictionary can be built from and an EDS written of: unique keys, ranges within
// their types and not empty, defaults within their ranges, texts that fit a transfer, and
// headers only before sub-entries of their own index.
template <std::size_t N>
constexpr bool od_table_valid(const std::array<OdRow, N>& rows) {
  for (std::size_t k = 0; k < N; ++k) {
    const OdEntry& e = rows[k].entry;
    if (rows[k].header) {
      if (k + 1 >= N || rows[k + 1].header || rows[k + 1].entry.index != e.index) {
        return false;
      }
      continue;
    }
    const bool text = e.type == OdType::kVisibleString;
    if (text != (rows[k].text != nullptr) ||
        (text &&
         (e.access != OdAccess::kConst || od_text_length(rows[k].text) > kOdMaxTextBytes))) {
      return false;
    }
    if (e.min > e.max || e.min < od_type_min(e.type) || e.max > od_type_max(e.type) ||
        e.value < e.min || e.value > e.max) {
      return false;
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (!rows[j].header && rows[j].entry.index == e.index && rows[j].entry.sub == e.sub) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace antsm::protocol
