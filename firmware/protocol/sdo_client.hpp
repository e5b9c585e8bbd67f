// SDO client of CiA 301 §7.2.4, as an NMT master uses it to identify and configure its
// slaves: one transfer at a time with one server, an expedited download of 1-4 bytes, and an
// upload of up to 4 bytes, expedited or segmented (a server may answer any read segmented).
//   upload:   0x40 idx sub -> 0x4F/0x4B/0x47/0x43 (expedited, 1-4 bytes; 0x42 size not
//             indicated: 4) or 0x41/0x40 (segmented), then 0x60/0x70 -> segments 0x0t..;
//   download: 0x2F/0x2B/0x27/0x23 idx sub data -> 0x60 idx sub;
//   abort:    0x80 idx sub code, either side.
// What it checks of each response: the server's COB-ID 0x580 + node-ID and DLC 8 (other
// frames are not its concern: ignored, a wrong DLC counted); the multiplexer of an initiate
// response or an abort (another one is a stale answer to a transfer the client gave up, e.g.
// when the server rebooted: ignored, where CANopenNode's client aborts with 0x06040043; the
// deadline still runs); the command specifier the step expects (0x05040001), the toggle bit
// of a segment (0x05030000), and a value that fits 4 bytes
// (0x06070012: a segmented answer has one segment, since every other carries 7 bytes) and,
// segmented, at least one byte and the size indicated (0x06070010). Each failure aborts the
// transfer towards the server with that code; the server's own abort fails it with the server's
// code; no response within the timeout aborts it with 0x05040000 (poll()). Nothing is allocated;
// nothing a server sends can make it read or write outside its 4-byte value.
#pragma once

#include "firmware/math/types.hpp"
#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/cob_id.hpp"
#include "firmware/protocol/od_result.hpp"

#include <cstdint>
#include <optional>

namespace antsm::protocol {

enum class SdoClientState : std::uint8_t { kIdle, kBusy, kDone, kFailed };

struct SdoTransferResult {
  std::uint32_t value = 0;       // an upload's value (little-endian bytes, zero-extended)
  std::uint8_t bytes = 0;        // bytes uploaded
  std::uint32_t abort_code = 0;  // kFailed: the server's or the client's abort code
  bool server_aborted = false;   // the server sent the abort (false: the client did)
};

struct SdoClientCounters {
  std::uint32_t transfers = 0;
  std::uint32_t failures = 0;
  std::uint32_t timeouts = 0;
  std::uint32_t rejected = 0;  // responses with a DLC other than 8
};

class SdoClient {
 public:
  explicit SdoClient(TimeNs timeout_ns) : timeout_ns_(timeout_ns) {}

  // The request that starts a read of (index, sub) on `server` (a transfer in progress is
  // dropped without an abort: the server replaces it by the new initiate).
  CanFrame upload(std::uint8_t server, std::uint16_t index, std::uint8_t sub, TimeNs now) {
    begin(server, index, sub, Step::kUploadInitiate, now);
    return request(0x40);
  }

  // The request that writes the `bytes` (1-4) low bytes of `raw` to (index, sub).
  CanFrame download(std::uint8_t server, std::uint16_t index, std::uint8_t sub, std::uint32_t raw,
                    std::uint8_t bytes, TimeNs now) {
    bytes = bytes < 1 ? 1 : (bytes > 4 ? 4 : bytes);
    begin(server, index, sub, Step::kDownload, now);
    CanFrame f = request(static_cast<std::uint8_t>(0x23U | ((4U - bytes) << 2U)));
    put_le(f.data, 4, bytes, raw);
    return f;
  }

  // A frame from the bus; returns what the client sends in reply (the next segment request
  // or an abort), if anything.
  std::optional<CanFrame> on_frame(const CanFrame& f,
                                   TimeNs /*now: the deadline runs from the request*/) {
    if (state_ != SdoClientState::kBusy || f.extended || f.remote || f.id != kCobSdoTx + server_) {
      return std::nullopt;
    }
    if (f.dlc != 8) {
      ++counters_.rejected;
      return std::nullopt;
    }
    const auto scs = static_cast<std::uint8_t>(f.data[0] >> 5U);
    const bool ours = get_le(f.data, 1, 2) == index_ && f.data[3] == sub_;
    if ((step_ != Step::kUploadSegment || scs == 4) && !ours) {
      return std::nullopt;  // a stale answer to a transfer given up (the deadline still runs)
    }
    if (scs == 4) {
      result_.abort_code = get_le(f.data, 4, 4);
      result_.server_aborted = true;
      finish(SdoClientState::kFailed);
      return std::nullopt;
    }
    switch (step_) {
      case Step::kDownload:
        return scs == 3 ? done() : fail(sdo_abort::kCommandSpecifier);
      case Step::kUploadInitiate:
        return scs == 2 ? upload_initiated(f) : fail(sdo_abort::kCommandSpecifier);
      case Step::kUploadSegment:
        return scs == 0 ? segment(f) : fail(sdo_abort::kCommandSpecifier);
    }
    return std::nullopt;
  }

  // The abort of a transfer not finished within the timeout of its request (one deadline for
  // the whole transfer: a server cannot hold it open by answering slowly).
  std::optional<CanFrame> poll(TimeNs now) {
    if (state_ != SdoClientState::kBusy || now - last_ns_ <= timeout_ns_) {
      return std::nullopt;
    }
    ++counters_.timeouts;
    return fail(sdo_abort::kTimeout);
  }

  // Forget the transfer without a word (the server rebooted: it has forgotten it too).
  void abandon() { state_ = SdoClientState::kIdle; }

  SdoClientState state() const { return state_; }
  bool busy() const { return state_ == SdoClientState::kBusy; }
  std::uint8_t server() const { return server_; }
  const SdoTransferResult& result() const { return result_; }
  const SdoClientCounters& counters() const { return counters_; }

 private:
  enum class Step : std::uint8_t { kDownload, kUploadInitiate, kUploadSegment };
  static constexpr std::uint8_t kMaxBytes = 4;

  void begin(std::uint8_t server, std::uint16_t index, std::uint8_t sub, Step step, TimeNs now) {
    server_ = server;
    index_ = index;
    sub_ = sub;
    step_ = step;
    last_ns_ = now;
    toggle_ = 0;
    indicated_ = 0;
    sized_ = false;
    result_ = {};
    state_ = SdoClientState::kBusy;
    ++counters_.transfers;
  }

  CanFrame request(std::uint8_t cmd) const {
    CanFrame f;
    f.id = kCobSdoRx + server_;
    f.dlc = 8;
    f.data[0] = cmd;
    put_le(f.data, 1, 2, index_);
    f.data[3] = sub_;
    return f;
  }

  std::optional<CanFrame> upload_initiated(const CanFrame& f) {
    const bool expedited = (f.data[0] & 0x02U) != 0;
    const bool sized = (f.data[0] & 0x01U) != 0;
    if (expedited) {
      result_.bytes = sized ? static_cast<std::uint8_t>(4U - ((f.data[0] >> 2U) & 0x03U)) : 4;
      result_.value = get_le(f.data, 4, result_.bytes);
      return done();
    }
    const std::uint32_t size = sized ? get_le(f.data, 4, 4) : 0;
    if (size > kMaxBytes) {
      return fail(sdo_abort::kLengthTooHigh);
    }
    sized_ = sized;
    indicated_ = static_cast<std::uint8_t>(size);
    step_ = Step::kUploadSegment;
    return request_segment();
  }

  std::optional<CanFrame> request_segment() const {
    CanFrame f;
    f.id = kCobSdoRx + server_;
    f.dlc = 8;
    f.data[0] = static_cast<std::uint8_t>(0x60U | (static_cast<unsigned>(toggle_) << 4U));
    return f;
  }

  std::optional<CanFrame> segment(const CanFrame& f) {
    if (((f.data[0] >> 4U) & 0x01U) != toggle_) {
      return fail(sdo_abort::kToggleBit);
    }
    const auto n = static_cast<std::uint8_t>(7U - ((f.data[0] >> 1U) & 0x07U));
    const bool last = (f.data[0] & 0x01U) != 0;
    // Every segment but the last carries 7 bytes (CiA 301 segment upload), more than 4.
    if (!last || result_.bytes + n > kMaxBytes) {
      return fail(sdo_abort::kLengthTooHigh);
    }
    for (std::uint8_t k = 0; k < n; ++k) {
      result_.value |= static_cast<std::uint32_t>(f.data[1U + k])
                       << (8U * static_cast<unsigned>(result_.bytes + k));
    }
    result_.bytes = static_cast<std::uint8_t>(result_.bytes + n);
    const bool fits = result_.bytes > 0 && (!sized_ || indicated_ == result_.bytes);
    return fits ? done() : fail(sdo_abort::kLengthMismatch);
  }

  std::optional<CanFrame> done() {
    finish(SdoClientState::kDone);
    return std::nullopt;
  }

  CanFrame fail(std::uint32_t code) {
    result_.abort_code = code;
    result_.server_aborted = false;
    finish(SdoClientState::kFailed);
    CanFrame f = request(0x80);
    put_le(f.data, 4, 4, code);
    return f;
  }

  void finish(SdoClientState s) {
    state_ = s;
    if (s == SdoClientState::kFailed) {
      ++counters_.failures;
    }
  }

  TimeNs timeout_ns_;
  TimeNs last_ns_ = 0;
  SdoTransferResult result_{};
  SdoClientCounters counters_{};
  std::uint16_t index_ = 0;
  std::uint8_t server_ = 0;
  std::uint8_t sub_ = 0;
  std::uint8_t toggle_ = 0;
  std::uint8_t indicated_ = 0;  // a segmented upload's indicated size (sized_)
  bool sized_ = false;
  Step step_ = Step::kDownload;
  SdoClientState state_ = SdoClientState::kIdle;
};

}  // namespace antsm::protocol
