// fuzz_sdo_server: SdoServer::handle over the joint-board object dictionary (plus one
// write-only object if it has room), with writes allowed or refused per request. Checks:
//  - frames not addressed to the server get no answer; a request with DLC != 8 gets none and
//    is counted; a client abort is counted and not answered;
//  - every answer is a standard 8-byte data frame on 0x580 + node-ID; an initiation's answer
//    echoes the request's index and sub-index, with command byte 0x80 (abort), 0x60
//    (download) or 0x43/47/4B/4F (expedited upload of the object's size) or 0x41
//    (segmented upload of a text longer than four bytes, its length indicated);
//  - a segment request without a transfer is aborted with 0x05040001; within one, the
//    answer is a segment of its kind (0x0t.. upload, 0x20/0x30 download) or an abort; a
//    segmented download changes only its own object, and only at its last segment;
//  - aborts carry a CiA 301 Table 22 code, and the code the situation calls for (unknown
//    object or sub-index, read-only, write-only, device state, command specifier);
//  - an upload answers the object's value; a download succeeds only on a writable object of
//    the right size with writes allowed, stores exactly the value sent and nothing else;
//  - read-only and const objects never change, no value ever leaves its range, and nothing
//    changes while writes are refused.
// Input: a node-ID byte, then records: op byte (bit 0: writes allowed; bit 7: an SDO request
// on this node's COB-ID follows as 8 data bytes, otherwise a frame record).
#include "firmware/node/joint_board_dictionary.hpp"
#include "firmware/protocol/sdo_server.hpp"
#include "tests/fuzz/fuzz_support.hpp"

#include <array>
#include <cstdint>

namespace antsm::fuzz {
namespace {

using namespace antsm::protocol;
using Dictionary = node::JointBoardDictionary;

constexpr std::uint16_t kWriteOnlyIndex = 0x2200;

bool cia301_abort(std::uint32_t code) {
  static constexpr std::array<std::uint32_t, 30> kCodes{
      0x05030000, 0x05040000, 0x05040001, 0x05040002, 0x05040003, 0x05040004,
      0x05040005, 0x06010000, 0x06010001, 0x06010002, 0x06020000, 0x06040041,
      0x06040042, 0x06040043, 0x06040047, 0x06060000, 0x06070010, 0x06070012,
      0x06070013, 0x06090011, 0x06090030, 0x06090031, 0x06090032, 0x06090036,
      0x060A0023, 0x08000000, 0x08000020, 0x08000021, 0x08000022, 0x08000023};
  for (std::uint32_t c : kCodes) {
    if (c == code) {
      return true;
    }
  }
  return code == 0x08000024;
}

bool same_counters(const SdoCounters& a, const SdoCounters& b) {
  return a.uploads == b.uploads && a.downloads == b.downloads && a.aborts_sent == b.aborts_sent &&
         a.aborts_received == b.aborts_received && a.rejected == b.rejected;
}

// Entries other than `except` (or all, if nullptr) hold the values they held before.
bool unchanged(const Dictionary& before, const Dictionary& after, const OdEntry* except) {
  for (std::size_t k = 0; k < after.size(); ++k) {
    const OdEntry& e = after.at(k);
    const bool skip = except != nullptr && e.index == except->index && e.sub == except->sub;
    if (!skip && e.value != before.at(k).value) {
      return false;
    }
  }
  return true;
}

void check_dictionary(const Dictionary& initial, const Dictionary& od) {
  for (std::size_t k = 0; k < od.size(); ++k) {
    const OdEntry& e = od.at(k);
    FUZZ_CHECK(e.value >= e.min && e.value <= e.max, "0x%04x:%u out of range", e.index, e.sub);
    if (e.access == OdAccess::kReadOnly || e.access == OdAccess::kConst) {
      FUZZ_CHECK(e.value == initial.at(k).value, "read-only 0x%04x:%u changed", e.index, e.sub);
    }
  }
}

// The object of the segmented transfer in progress, if any (what the fuzzer expects the
// server to hold).
struct Transfer {
  bool active = false;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
};

void check_abort(const CanFrame& f, const Dictionary& before, std::uint32_t code, bool writable) {
  FUZZ_CHECK(cia301_abort(code), "abort code 0x%08x is not CiA 301", code);
  const auto ccs = static_cast<unsigned>(f.data[0] >> 5U);
  const auto index = static_cast<std::uint16_t>(get_le(f.data, 1, 2));
  const OdEntry* e = before.find(index, f.data[3]);
  const bool expedited_download = ccs == 1 && (f.data[0] & 0x02U) != 0;
  if (ccs != 1 && ccs != 2) {
    FUZZ_CHECK(code == sdo_abort::kCommandSpecifier, "ccs %u: 0x%08x", ccs, code);
  } else if (e == nullptr) {
    const std::uint32_t want =
        before.has_index(index) ? sdo_abort::kNoSubIndex : sdo_abort::kNoObject;
    FUZZ_CHECK(code == want, "missing 0x%04x:%u: 0x%08x", index, f.data[3], code);
  } else if (ccs == 2) {
    FUZZ_CHECK(e->access == OdAccess::kWriteOnly && code == sdo_abort::kWriteOnly,
               "upload of 0x%04x:%u: 0x%08x", index, f.data[3], code);
  } else if (e->access == OdAccess::kReadOnly || e->access == OdAccess::kConst) {
    FUZZ_CHECK(code == sdo_abort::kReadOnly, "write to read-only: 0x%08x", code);
  } else if (!expedited_download) {
    FUZZ_CHECK(code == sdo_abort::kLengthTooHigh || code == sdo_abort::kLengthTooLow,
               "segmented download of 0x%04x:%u: 0x%08x", index, f.data[3], code);
  } else if (code == sdo_abort::kDeviceState) {
    FUZZ_CHECK(!writable, "device state abort with writes allowed");
  } else {
    FUZZ_CHECK(code == sdo_abort::kLengthTooHigh || code == sdo_abort::kLengthTooLow ||
                   code == sdo_abort::kValueTooHigh || code == sdo_abort::kValueTooLow,
               "download of 0x%04x:%u: 0x%08x", index, f.data[3], code);
  }
}

void check_upload(const CanFrame& f, const CanFrame& r, const Dictionary& before) {
  FUZZ_CHECK(f.data[0] >> 5U == 2, "upload answer to ccs %u", f.data[0] >> 5U);
  const auto index = static_cast<std::uint16_t>(get_le(f.data, 1, 2));
  const OdEntry* e = before.find(index, f.data[3]);
  FUZZ_CHECK(e != nullptr && e->access != OdAccess::kWriteOnly, "upload of a missing object");
  if (e->type == OdType::kVisibleString) {
    const std::size_t n = od_text_length(before.text(index, f.data[3]));
    FUZZ_CHECK(n > 4 ? r.data[0] == 0x41 && get_le(r.data, 4, 4) == n
                     : r.data[0] == 0x43U + ((4U - n) << 2U),
               "text upload cmd 0x%02x", r.data[0]);
    return;
  }
  const std::size_t n = 4U - ((r.data[0] >> 2U) & 0x03U);
  FUZZ_CHECK(n == od_size(e->type), "upload size %zu", n);
  FUZZ_CHECK(get_le(r.data, 4, n) == od_to_raw(e->type, e->value), "upload value");
  for (std::size_t k = 4 + n; k < 8; ++k) {
    FUZZ_CHECK(r.data[k] == 0, "upload padding byte %zu", k);
  }
}

void check_download(const CanFrame& f, const Dictionary& before, const Dictionary& od,
                    bool writable) {
  FUZZ_CHECK(f.data[0] >> 5U == 1, "download answer to ccs %u", f.data[0] >> 5U);
  if ((f.data[0] & 0x02U) == 0) {  // a segmented download begins: nothing is stored yet
    FUZZ_CHECK(unchanged(before, od, nullptr), "a segmented initiation stored a value");
    return;
  }
  FUZZ_CHECK(writable, "download acknowledged: cmd 0x%02x with writes refused", f.data[0]);
  const OdEntry* e = od.find(static_cast<std::uint16_t>(get_le(f.data, 1, 2)), f.data[3]);
  FUZZ_CHECK(e != nullptr, "download of a missing object");
  FUZZ_CHECK(e->access == OdAccess::kReadWrite || e->access == OdAccess::kWriteOnly,
             "download to 0x%04x:%u", e->index, e->sub);
  const std::size_t n = od_size(e->type);
  if ((f.data[0] & 0x01U) != 0) {
    FUZZ_CHECK(4U - ((f.data[0] >> 2U) & 0x03U) == n, "size indicated");
  }
  FUZZ_CHECK(e->value == od_from_raw(e->type, get_le(f.data, 4, n)), "stored value");
  FUZZ_CHECK(unchanged(before, od, e), "a download changed another object");
}

// A segment request (ccs 0 or 3) and its answer.
void check_segment(const CanFrame& f, const CanFrame& r, const Dictionary& before,
                   const Dictionary& od, Transfer& t) {
  const auto ccs = static_cast<unsigned>(f.data[0] >> 5U);
  if (!t.active) {
    FUZZ_CHECK(r.data[0] == 0x80 && get_le(r.data, 4, 4) == sdo_abort::kCommandSpecifier,
               "a segment without a transfer: cmd 0x%02x", r.data[0]);
    FUZZ_CHECK(unchanged(before, od, nullptr), "a stray segment changed the dictionary");
    return;
  }
  const OdEntry* e = od.find(t.index, t.sub);
  FUZZ_CHECK(e != nullptr, "a transfer of a missing object");
  FUZZ_CHECK(unchanged(before, od, e), "a segment changed another object");
  if (r.data[0] == 0x80) {
    // Toggle, length, the value's checks, or a segment of the other kind.
    FUZZ_CHECK(cia301_abort(get_le(r.data, 4, 4)), "segment abort 0x%08x", get_le(r.data, 4, 4));
    FUZZ_CHECK(get_le(r.data, 1, 2) == t.index && r.data[3] == t.sub,
               "a segment abort names its transfer");
    t.active = false;
    return;
  }
  if (ccs == 3) {
    FUZZ_CHECK((r.data[0] & 0xE0U) == 0x00, "upload segment answer 0x%02x", r.data[0]);
    FUZZ_CHECK((r.data[0] & 0x10U) == (f.data[0] & 0x10U), "upload segment toggle");
    t.active = (r.data[0] & 0x01U) == 0;
  } else {
    FUZZ_CHECK((r.data[0] & 0xEFU) == 0x20, "download segment answer 0x%02x", r.data[0]);
    FUZZ_CHECK((r.data[0] & 0x10U) == (f.data[0] & 0x10U), "download segment toggle");
    const bool last = (f.data[0] & 0x01U) != 0;
    if (!last) {
      FUZZ_CHECK(e->value == before.find(t.index, t.sub)->value, "stored before the end");
    }
    t.active = !last;
  }
}

void handle(SdoServer& server, Dictionary& od, const Dictionary& initial, const CanFrame& f,
            bool writable, std::uint8_t node, Transfer& t) {
  const Dictionary before = od;
  const SdoCounters c0 = server.counters();
  const auto r = server.handle(f, od, OdOpenAccess{writable}, 0);
  const SdoCounters& c = server.counters();
  check_dictionary(initial, od);
  if (!writable) {
    FUZZ_CHECK(unchanged(before, od, nullptr), "changed with writes refused");
  }
  if (f.extended || f.remote || f.id != kCobSdoRx + node) {
    FUZZ_CHECK(!r && same_counters(c0, c), "answered a frame for 0x%x", f.id);
    return;
  }
  if (f.dlc != 8) {
    FUZZ_CHECK(!r && c.rejected == c0.rejected + 1, "DLC %u not rejected", f.dlc);
    return;
  }
  const auto ccs = static_cast<unsigned>(f.data[0] >> 5U);
  if (ccs == 4) {
    FUZZ_CHECK(!r && c.aborts_received == c0.aborts_received + 1, "client abort");
    t.active = false;
    FUZZ_CHECK(!server.transfer_in_progress(), "a client abort left the transfer");
    return;
  }
  FUZZ_CHECK(r.has_value(), "no answer to a well-formed request");
  FUZZ_CHECK(r->id == kCobSdoTx + node && r->dlc == 8 && !r->extended && !r->remote,
             "answer id 0x%x dlc %u", r->id, r->dlc);
  if (ccs == 0 || ccs == 3) {
    check_segment(f, *r, before, od, t);
    FUZZ_CHECK(server.transfer_in_progress() == t.active, "transfer state");
    return;
  }
  t.active = false;
  FUZZ_CHECK(r->data[1] == f.data[1] && r->data[2] == f.data[2] && r->data[3] == f.data[3],
             "answer multiplexer");
  const std::uint8_t cmd = r->data[0];
  if (cmd == 0x80) {
    check_abort(f, before, get_le(r->data, 4, 4), writable);
    FUZZ_CHECK(unchanged(before, od, nullptr) && c.aborts_sent == c0.aborts_sent + 1, "abort");
  } else if (cmd == 0x60) {
    check_download(f, before, od, writable);
    const bool segmented = (f.data[0] & 0x02U) == 0;
    FUZZ_CHECK(get_le(r->data, 4, 4) == 0 && c.downloads == c0.downloads + (segmented ? 0U : 1U),
               "download");
    t = {segmented, static_cast<std::uint16_t>(get_le(f.data, 1, 2)), f.data[3]};
  } else {
    FUZZ_CHECK(cmd == 0x41 || cmd == 0x43 || cmd == 0x47 || cmd == 0x4B || cmd == 0x4F,
               "cmd 0x%02x", cmd);
    check_upload(f, *r, before);
    FUZZ_CHECK(unchanged(before, od, nullptr) && c.uploads == c0.uploads + (cmd == 0x41 ? 0U : 1U),
               "upload");
    t = {cmd == 0x41, static_cast<std::uint16_t>(get_le(f.data, 1, 2)), f.data[3]};
  }
  FUZZ_CHECK(server.transfer_in_progress() == t.active, "transfer state after initiation");
}

}  // namespace
}  // namespace antsm::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace antsm::fuzz;
  Bytes in(data, size);
  const auto node = static_cast<std::uint8_t>(in.u8() % 127U + 1U);
  Dictionary od;
  FUZZ_CHECK(antsm::node::build_joint_board_dictionary(od, {}), "the dictionary does not build");
  if (od.size() < antsm::node::kJointBoardObjects) {  // room left for a write-only object
    od.add({kWriteOnlyIndex, 0, OdType::kU8, OdAccess::kWriteOnly, 0, 1, 0});
  }
  const Dictionary initial = od;
  SdoServer server(node);
  Transfer transfer;
  while (!in.empty()) {
    const std::uint8_t op = in.u8();
    CanFrame f;
    if ((op & 0x80U) != 0) {
      f.id = kCobSdoRx + node;
      f.dlc = 8;
      for (auto& b : f.data) {
        b = in.u8();
      }
    } else {
      f = frame(in);
    }
    handle(server, od, initial, f, (op & 0x01U) != 0, node, transfer);
  }
  return 0;
}
