// SDO server of CiA 301 §7.2.4 over an ObjectDictionary, expedited and segmented: requests
// on COB-ID 0x600 + node-ID, responses on 0x580 + node-ID, always 8 bytes.
//   upload (read):     client 0x40 idx sub -> server 0x4F/0x4B/0x47/0x43 idx sub data
//                      (expedited, 1/2/3/4 bytes), or 0x41 idx sub size (segmented) and
//                      then per client 0x60/0x70 (toggle) a segment 0x0t of up to 7 bytes,
//                      c = 1 on the last;
//   download (write):  client 0x2F/0x2B/0x27/0x23 (or 0x22: size not indicated) idx sub data
//                      -> server 0x60 idx sub; or segmented: client 0x21 idx sub size (0x20:
//                      none indicated) -> 0x60, then segments 0x0t.. -> 0x20/0x30;
//   abort:             0x80 idx sub code (u32), CiA 301 Table 22.
// One transfer at a time: a new initiate replaces an unfinished one (a client that timed out
// starts again without an abort; CANopenNode aborts the new request instead), a
// segment with the wrong toggle bit aborts it (0x05030000), a segment without a transfer is
// answered 0x05040001, and a transfer without a request for kTimeoutNs is aborted by poll()
// (0x05040000). A segmented download is written when its last segment arrives, with the same
// checks as an expedited one; nothing is stored before. Block transfers are answered with an
// abort (0x05040001, command specifier not valid). A request with DLC != 8 cannot be
// answered (its index may be missing): it is rejected and counted without a response.
// Whether a read or write succeeds is the dictionary's answer (OdResult) and the node's
// policy's; the abort code it becomes comes from od_result.hpp, the only mapping.
#pragma once

#include "firmware/math/types.hpp"
#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/cob_id.hpp"
#include "firmware/protocol/object_dictionary.hpp"
#include "firmware/protocol/od_result.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace antsm::protocol {

struct SdoCounters {
  std::uint32_t uploads = 0;
  std::uint32_t downloads = 0;
  std::uint32_t aborts_sent = 0;
  std::uint32_t aborts_received = 0;
  std::uint32_t rejected = 0;  // DLC != 8
  std::uint32_t timeouts = 0;  // segmented transfers the client left unfinished
};

class SdoServer {
 public:
  // The server's segment timeout: CiA 301 leaves it to the device; 1 s as CANopenNode's
  // default, far above a master's segment interval and short enough to free the server.
  static constexpr TimeNs kTimeoutNs = 1'000'000'000;

  explicit SdoServer(std::uint8_t node_id) : node_(node_id) {}

  // The response to a request addressed to this server, or nothing (not for us, or
  // unanswerable). The policy has its say on every read and write (OdOpenAccess{false}:
  // every write refused with 0x08000022).
  template <std::size_t N, OdAccessPolicy P>
  std::optional<CanFrame> handle(const CanFrame& f, ObjectDictionary<N>& od, const P& policy,
                                 TimeNs now) {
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
    last_ns_ = now;
    switch (ccs) {
      case 0:
        return download_segment(od, f, policy);
      case 1:
        state_ = State::kIdle;
        return initiate_download(od, f, index, sub, policy);
      case 2:
        state_ = State::kIdle;
        return initiate_upload(od, index, sub, policy);
      case 3:
        return upload_segment(f);
      case 4:  // abort from the client: nothing to answer
        ++counters_.aborts_received;
        state_ = State::kIdle;
        return std::nullopt;
      default:  // block transfers (5, 6) and 7
        state_ = State::kIdle;
        return abort(index, sub, sdo_abort::kCommandSpecifier);
    }
  }
  template <std::size_t N>
  std::optional<CanFrame> handle(const CanFrame& f, ObjectDictionary<N>& od, bool writable = true) {
    return handle(f, od, OdOpenAccess{writable}, 0);
  }

  // The abort of a segmented transfer the client left for kTimeoutNs; call with the time.
  std::optional<CanFrame> poll(TimeNs now) {
    if (state_ == State::kIdle || now - last_ns_ <= kTimeoutNs) {
      return std::nullopt;
    }
    ++counters_.timeouts;
    state_ = State::kIdle;
    return abort(index_, sub_, sdo_abort::kTimeout);
  }

  // The node reset its communication (or left the states with SDO): any transfer is dropped
  // without an answer, as the client's own timeout will tell it.
  void abandon() { state_ = State::kIdle; }

  bool transfer_in_progress() const { return state_ != State::kIdle; }
  const SdoCounters& counters() const { return counters_; }

  // Client side helpers (for masters and tests).
  static CanFrame upload_request(std::uint8_t node, std::uint16_t index, std::uint8_t sub) {
    return frame(kCobSdoRx + node, 0x40, index, sub);
  }
  static CanFrame download_request(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                                   std::uint32_t raw, std::size_t bytes) {
    bytes = bytes < 1 ? 1 : (bytes > 4 ? 4 : bytes);  // an expedited download carries 1-4
    CanFrame f = frame(kCobSdoRx + node, static_cast<std::uint8_t>(0x23U | ((4U - bytes) << 2U)),
                       index, sub);
    put_le(f.data, 4, bytes, raw);
    return f;
  }

 private:
  enum class State : std::uint8_t { kIdle, kUpload, kDownload };
  static constexpr std::size_t kSegmentBytes = 7;

  static CanFrame frame(std::uint32_t id, std::uint8_t cmd, std::uint16_t index, std::uint8_t sub) {
    CanFrame f;
    f.id = id;
    f.dlc = 8;
    f.data[0] = cmd;
    put_le(f.data, 1, 2, index);
    f.data[3] = sub;
    return f;
  }
  CanFrame segment_frame(std::uint8_t cmd) const {
    CanFrame f;
    f.id = kCobSdoTx + node_;
    f.dlc = 8;
    f.data[0] = cmd;
    return f;
  }

  CanFrame abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
    ++counters_.aborts_sent;
    state_ = State::kIdle;
    CanFrame f = frame(kCobSdoTx + node_, 0x80, index, sub);
    put_le(f.data, 4, 4, code);
    return f;
  }
  std::uint8_t toggle_bit() const { return toggle_ ? 0x10U : 0x00U; }
  // A segment of the other kind ends the transfer in progress (named in the abort); one
  // without a transfer names no object (a segment's bytes 1-7 are data, not a multiplexer).
  CanFrame stray_segment() {
    if (state_ != State::kIdle) {
      return abort(index_, sub_, sdo_abort::kCommandSpecifier);
    }
    return abort(0, 0, sdo_abort::kCommandSpecifier);
  }

  template <std::size_t N, OdAccessPolicy P>
  CanFrame initiate_upload(const ObjectDictionary<N>& od, std::uint16_t index, std::uint8_t sub,
                           const P& policy) {
    const OdRead r = od.read(index, sub, policy);
    if (r.result != OdResult::kOk) {
      return abort(index, sub, sdo_abort_code(r.result));
    }
    const std::string_view text =
        r.text == nullptr ? std::string_view{} : std::string_view(r.text, r.bytes);
    if (r.text == nullptr || (r.bytes >= 1 && r.bytes <= 4)) {
      std::uint32_t raw = r.raw;
      for (std::size_t k = 0; k < text.size(); ++k) {
        raw |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(text[k])) << (8U * k);
      }
      CanFrame f = frame(kCobSdoTx + node_,
                         static_cast<std::uint8_t>(0x43U | ((4U - r.bytes) << 2U)), index, sub);
      put_le(f.data, 4, r.bytes, raw);
      ++counters_.uploads;
      return f;
    }
    // Segmented: the text is copied now, so the client gets one consistent value.
    size_ = r.bytes < buffer_.size() ? r.bytes : buffer_.size();
    for (std::size_t k = 0; k < size_; ++k) {
      buffer_[k] = static_cast<std::uint8_t>(text[k]);
    }
    begin(State::kUpload, index, sub);
    CanFrame f = frame(kCobSdoTx + node_, 0x41, index, sub);
    put_le(f.data, 4, 4, static_cast<std::uint32_t>(size_));
    return f;
  }

  CanFrame upload_segment(const CanFrame& req) {
    if (state_ != State::kUpload) {
      return stray_segment();
    }
    if ((req.data[0] & 0x10U) != toggle_bit()) {
      return abort(index_, sub_, sdo_abort::kToggleBit);
    }
    const std::size_t left = size_ - offset_;
    const std::size_t n = left < kSegmentBytes ? left : kSegmentBytes;
    const bool last = n == left;
    CanFrame f = segment_frame(
        static_cast<std::uint8_t>(toggle_bit() | ((kSegmentBytes - n) << 1U) | (last ? 1U : 0U)));
    for (std::size_t k = 0; k < n; ++k) {
      f.data[1 + k] = buffer_[offset_ + k];
    }
    offset_ += n;
    toggle_ = !toggle_;
    if (last) {
      state_ = State::kIdle;
      ++counters_.uploads;
    }
    return f;
  }

  template <std::size_t N, OdAccessPolicy P>
  CanFrame initiate_download(ObjectDictionary<N>& od, const CanFrame& f, std::uint16_t index,
                             std::uint8_t sub, const P& policy) {
    const std::uint8_t cmd = f.data[0];
    const bool expedited = (cmd & 0x02U) != 0;
    const bool size_indicated = (cmd & 0x01U) != 0;
    if (expedited) {
      const std::size_t indicated = size_indicated ? 4U - ((cmd >> 2U) & 0x03U) : 0U;
      return finish_download(od, index, sub, get_le(f.data, 4, 4), indicated, policy);
    }
    // Segmented: the entry must take a download of the indicated size; the value itself is
    // judged when it is complete.
    const std::uint32_t indicated = size_indicated ? get_le(f.data, 4, 4) : 0U;
    const OdResult r = od.prepare_write(index, sub, indicated);
    if (r != OdResult::kOk) {
      return abort(index, sub, sdo_abort_code(r));
    }
    size_ = indicated;
    begin(State::kDownload, index, sub);
    return frame(kCobSdoTx + node_, 0x60, index, sub);
  }

  template <std::size_t N, OdAccessPolicy P>
  CanFrame download_segment(ObjectDictionary<N>& od, const CanFrame& req, const P& policy) {
    if (state_ != State::kDownload) {
      return stray_segment();
    }
    const std::uint8_t cmd = req.data[0];
    if ((cmd & 0x10U) != toggle_bit()) {
      return abort(index_, sub_, sdo_abort::kToggleBit);
    }
    const std::size_t n = kSegmentBytes - ((cmd >> 1U) & 0x07U);
    // No entry takes more than four bytes: anything beyond is too long for it.
    if (offset_ + n > 4 || (size_ != 0 && offset_ + n > size_)) {
      return abort(index_, sub_, sdo_abort::kLengthTooHigh);
    }
    for (std::size_t k = 0; k < n; ++k) {
      buffer_[offset_ + k] = req.data[1 + k];
    }
    offset_ += n;
    const auto answer = static_cast<std::uint8_t>(0x20U | toggle_bit());
    toggle_ = !toggle_;
    if ((cmd & 0x01U) == 0) {
      return segment_frame(answer);
    }
    state_ = State::kIdle;
    if (offset_ == 0 || (size_ != 0 && offset_ != size_)) {
      return abort(index_, sub_, sdo_abort::kLengthTooLow);
    }
    std::uint32_t raw = 0;
    for (std::size_t k = 0; k < offset_; ++k) {
      raw |= static_cast<std::uint32_t>(buffer_[k]) << (8U * k);
    }
    const CanFrame done = finish_download(od, index_, sub_, raw, offset_, policy);
    return done.data[0] == 0x80 ? done : segment_frame(answer);
  }

  // An expedited download, or the end of a segmented one (`bytes` 0: size not indicated).
  template <std::size_t N, OdAccessPolicy P>
  CanFrame finish_download(ObjectDictionary<N>& od, std::uint16_t index, std::uint8_t sub,
                           std::uint32_t raw, std::size_t bytes, const P& policy) {
    const OdResult r = od.write(index, sub, raw, bytes, policy);
    if (r != OdResult::kOk) {
      return abort(index, sub, sdo_abort_code(r));
    }
    ++counters_.downloads;
    return frame(kCobSdoTx + node_, 0x60, index, sub);
  }

  void begin(State s, std::uint16_t index, std::uint8_t sub) {
    state_ = s;
    index_ = index;
    sub_ = sub;
    offset_ = 0;
    toggle_ = false;
  }

  std::uint8_t node_;
  SdoCounters counters_{};
  State state_ = State::kIdle;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  bool toggle_ = false;
  std::size_t size_ = 0;  // bytes of the transfer (a download: 0 if not indicated)
  std::size_t offset_ = 0;
  TimeNs last_ns_ = 0;
  std::array<std::uint8_t, kOdMaxTextBytes> buffer_{};
};

}  // namespace antsm::protocol
