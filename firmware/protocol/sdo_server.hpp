// Expedited SDO server of CiA 301 §7.2.4 over an ObjectDictionary: requests on COB-ID
// 0x600 + node-ID, responses on 0x580 + node-ID, always 8 bytes.
//   upload (read):     client 0x40 idx sub -> server 0x4F/0x4B/0x47/0x43 idx sub data
//                      (expedited, size indicated: 1/2/3/4 bytes)
//   download (write):  client 0x2F/0x2B/0x27/0x23 (or 0x22: size not indicated) idx sub data
//                      -> server 0x60 idx sub
//   abort:             0x80 idx sub code (u32), CiA 301 Table 22.
// Every object here fits four bytes, so segmented and block transfers are answered with
// an abort (0x05040001, command specifier not valid). A request with DLC != 8 cannot be
// answered (its index may be missing): it is rejected and counted without a response.
// Whether a read or write succeeds is the dictionary's answer (OdResult); the abort code
// it becomes comes from od_result.hpp, the only mapping.
#pragma once

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/cob_id.hpp"
#include "firmware/protocol/object_dictionary.hpp"
#include "firmware/protocol/od_result.hpp"

#include <cstdint>
#include <optional>

namespace antsm::protocol {

struct SdoCounters {
  std::uint32_t uploads = 0;
  std::uint32_t downloads = 0;
  std::uint32_t aborts_sent = 0;
  std::uint32_t aborts_received = 0;
  std::uint32_t rejected = 0;  // DLC != 8
};

class SdoServer {
 public:
  explicit SdoServer(std::uint8_t node_id) : node_(node_id) {}

  // The response to a request addressed to this server, or nothing (not for us, or
  // unanswerable). `writable` lets the node refuse writes in its current state (the
  // answer is then abort 0x08000022).
  template <std::size_t N>
  std::optional<CanFrame> handle(const CanFrame& f, ObjectDictionary<N>& od, bool writable = true) {
    if (f.extended || f.remote || f.id != kCobSdoRx + node_) {
      return std::nullopt;
    }
    if (f.dlc != 8) {
      ++counters_.rejected;
      return std::nullopt;
    }
    const auto index = static_cast<std::uint16_t>(get_le(f.data, 1, 2));
    const std::uint8_t sub = f.data[3];
    const auto ccs = static_cast<std::uint8_t>(f.data[0] >> 5U);
    if (ccs == 4) {  // abort from the client: nothing to answer
      ++counters_.aborts_received;
      return std::nullopt;
    }
    if (ccs == 2) {
      return upload(od, index, sub);
    }
    if (ccs == 1) {
      return download(od, f, index, sub, writable);
    }
    return abort(index, sub, sdo_abort::kCommandSpecifier);
  }

  const SdoCounters& counters() const { return counters_; }

  // Client side helpers (for masters and tests).
  static CanFrame upload_request(std::uint8_t node, std::uint16_t index, std::uint8_t sub) {
    CanFrame f = frame(kCobSdoRx + node, 0x40, index, sub);
    return f;
  }
  static CanFrame download_request(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                                   std::uint32_t raw, std::size_t bytes) {
    CanFrame f = frame(kCobSdoRx + node, static_cast<std::uint8_t>(0x23U | ((4U - bytes) << 2U)),
                       index, sub);
    put_le(f.data, 4, bytes, raw);
    return f;
  }

 private:
  static CanFrame frame(std::uint32_t id, std::uint8_t cmd, std::uint16_t index, std::uint8_t sub) {
    CanFrame f;
    f.id = id;
    f.dlc = 8;
    f.data[0] = cmd;
    put_le(f.data, 1, 2, index);
    f.data[3] = sub;
    return f;
  }

  CanFrame abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
    ++counters_.aborts_sent;
    CanFrame f = frame(kCobSdoTx + node_, 0x80, index, sub);
    put_le(f.data, 4, 4, code);
    return f;
  }

  template <std::size_t N>
  CanFrame upload(const ObjectDictionary<N>& od, std::uint16_t index, std::uint8_t sub) {
    const OdRead r = od.read(index, sub);
    if (r.result != OdResult::kOk) {
      return abort(index, sub, sdo_abort_code(r.result));
    }
    CanFrame f = frame(kCobSdoTx + node_, static_cast<std::uint8_t>(0x43U | ((4U - r.bytes) << 2U)),
                       index, sub);
    put_le(f.data, 4, r.bytes, r.raw);
    ++counters_.uploads;
    return f;
  }

  template <std::size_t N>
  CanFrame download(ObjectDictionary<N>& od, const CanFrame& f, std::uint16_t index,
                    std::uint8_t sub, bool writable) {
    const std::uint8_t cmd = f.data[0];
    const bool expedited = (cmd & 0x02U) != 0;
    const bool size_indicated = (cmd & 0x01U) != 0;
    if (!expedited) {
      return abort(index, sub, sdo_abort::kCommandSpecifier);  // segmented: not supported
    }
    const std::size_t indicated = size_indicated ? 4U - ((cmd >> 2U) & 0x03U) : 0U;
    const OdResult r = od.write(index, sub, get_le(f.data, 4, 4), indicated, writable);
    if (r != OdResult::kOk) {
      return abort(index, sub, sdo_abort_code(r));
    }
    ++counters_.downloads;
    return frame(kCobSdoTx + node_, 0x60, index, sub);
  }

  std::uint8_t node_;
  SdoCounters counters_{};
};

}  // namespace antsm::protocol
