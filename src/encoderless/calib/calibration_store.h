// Two-slot, power-cut-safe storage of one record (the CalibrationRecord by default) through the
// Storage seam (EEPROM on a board). Each slot holds a 10-byte header and the record:
//
//   offset 0  'E' 0x45, 1 'L' 0x4C      magic: "an Encoderless record lives here"
//          2  format version            the store's kVersion when it was written
//          3  commit marker             0xA5 = complete; anything else = not (yet) written
//          4  payload size, uint16 LE   bytes of the record
//          6  sequence, uint16 LE       +1 per save, compared with wrap-around
//          8  CRC-16/CCITT-FALSE, LE    over bytes 0–2, 4–7 and the payload (not the marker)
//         10  payload
//
// Slot A starts at the base address, slot B one stride later (256 bytes by default, so a later,
// larger format still finds an older record where it left it). A save goes to the slot that does
// NOT hold the newest record and never touches that one: it first clears the target's commit
// marker, then writes header and payload (only bytes that differ, to spare the EEPROM), reads the
// slot back, and sets the commit marker last. A cut anywhere leaves the target uncommitted (it is
// ignored) and the other slot as it was, so load() finds the old record or the new one, never a mix.
#ifndef ENCODERLESS_CALIB_CALIBRATION_STORE_H
#define ENCODERLESS_CALIB_CALIBRATION_STORE_H

#include <stddef.h>
#include <stdint.h>

#include "../core/crc.h"
#include "../core/status.h"
#include "calibration_record.h"

namespace encoderless {

/// Where the store lives by default: slot A at 0, slot B at 256 (512 bytes of a Uno's 1024).
constexpr uint16_t kCalibrationStoreBase = 0;
constexpr uint16_t kCalibrationSlotStride = 256;
constexpr uint16_t kCalibrationHeaderSize = 10;
constexpr uint8_t kCalibrationNoSlot = 0xFF;

/// What one slot holds.
enum class SlotState : uint8_t {
  Unused = 0,      ///< no commit marker: blank, erased, or a save that did not finish
  Valid = 1,       ///< committed, CRC good, current format
  OldVersion = 2,  ///< committed, CRC good, an older format (refused by load())
  NewerVersion = 3,///< committed, CRC good, a format newer than this code (refused; counts as corrupt)
  Corrupt = 4      ///< committed, but magic, size or CRC is wrong
};

/// Which slot load()/save() used, and what it held.
struct CalibrationSlotInfo {
  uint8_t slot;           ///< 0 = A, 1 = B, kCalibrationNoSlot = none
  uint16_t sequence;      ///< sequence number of that slot
  uint8_t formatVersion;  ///< format version found there (or written)
};

namespace detail {
constexpr uint8_t kStoreMagic0 = 0x45;
constexpr uint8_t kStoreMagic1 = 0x4C;
constexpr uint8_t kStoreCommitted = 0xA5;
constexpr uint8_t kStoreUncommitted = 0x00;

/// True if sequence a was written after b (16-bit serial-number arithmetic, wraps at 65535 -> 0).
inline bool sequenceNewer(uint16_t a, uint16_t b) {
  return uint16_t(a - b) != 0 && uint16_t(a - b) < 0x8000u;
}
}  // namespace detail

/// Storage: the Storage seam (core/seams.h). Record: a plain struct stored byte for byte.
/// kVersion: this code's format version of Record (1..255).
template <typename Storage, typename Record = CalibrationRecord, uint8_t kVersion = kCalibrationFormatVersion>
class CalibrationStore {
  static_assert(kVersion != 0, "format version 0 is reserved");

 public:
  /// base: address of slot A; stride: distance from slot A to slot B (>= slotBytes()).
  constexpr explicit CalibrationStore(Storage& storage, uint16_t base = kCalibrationStoreBase,
                            uint16_t stride = kCalibrationSlotStride)
      : storage_(storage), base_(base), stride_(stride) {}

  /// Bytes a slot occupies (header + record); the store spans stride + slotBytes() bytes.
  static constexpr uint16_t slotBytes() { return uint16_t(kCalibrationHeaderSize + sizeof(Record)); }

  /// False if the two slots do not fit in the storage or overlap (load/save then give InvalidArgument).
  bool fits() const {
    return stride_ >= slotBytes() && uint32_t(base_) + stride_ + slotBytes() <= storage_.size();
  }

  /// Reads the newest valid record into out (touched only on Ok). Returns Ok; Empty (nothing ever
  /// committed, or erased); OldVersion (only an older format is stored: refused, recalibrate);
  /// Corrupt (something committed, nothing readable); InvalidArgument (slots do not fit). Blocks on
  /// nothing but the storage reads (about 4 × slotBytes()).
  Status load(Record& out, CalibrationSlotInfo* info = nullptr) const {
    setInfo(info, kCalibrationNoSlot, SlotHeader());
    if (!fits()) return Status::InvalidArgument;
    SlotHeader h[2];
    const SlotState s[2] = {inspect(0, h[0]), inspect(1, h[1])};
    const int8_t pick = newest(s, h, SlotState::Valid);
    if (pick >= 0) {
      uint8_t* dst = reinterpret_cast<uint8_t*>(&out);
      const uint16_t at = payloadAddress(uint8_t(pick));
      for (uint16_t i = 0; i < sizeof(Record); ++i) dst[i] = storage_.read(uint16_t(at + i));
      setInfo(info, uint8_t(pick), h[pick]);
      return Status::Ok;
    }
    const int8_t old = newest(s, h, SlotState::OldVersion);
    if (old >= 0) {
      setInfo(info, uint8_t(old), h[old]);
      return Status::OldVersion;
    }
    if (s[0] == SlotState::Unused && s[1] == SlotState::Unused) return Status::Empty;
    return Status::Corrupt;
  }

  /// Stores rec in the slot not holding the newest record, with sequence + 1. Returns Ok;
  /// WriteFailed (a write was refused: the previous record is still the one load() returns);
  /// VerifyFailed (read-back differed: not committed, previous record kept); InvalidArgument.
  /// Blocks on the storage writes: on AVR ~3.4 ms per changed byte (first save ~0.6 s, a
  /// recalibration that changes 20 bytes ~70 ms); call it while the robot stands still.
  Status save(const Record& rec, CalibrationSlotInfo* info = nullptr) {
    setInfo(info, kCalibrationNoSlot, SlotHeader());
    if (!fits()) return Status::InvalidArgument;
    SlotHeader h[2];
    const SlotState s[2] = {inspect(0, h[0]), inspect(1, h[1])};
    // The newest record of any format that still reads back is what a cut must preserve.
    int8_t keep = newest(s, h, SlotState::Valid);
    const int8_t keepOld = newest(s, h, SlotState::OldVersion);
    if (keep < 0 || (keepOld >= 0 && detail::sequenceNewer(h[keepOld].sequence, h[keep].sequence)))
      keep = keepOld;
    const uint8_t target = keep == 0 ? 1 : 0;
    const uint16_t sequence = keep >= 0 ? uint16_t(h[keep].sequence + 1) : uint16_t(1);

    const uint16_t a = slotAddress(target);
    if (storage_.read(uint16_t(a + 3)) == detail::kStoreCommitted &&
        !storage_.write(uint16_t(a + 3), detail::kStoreUncommitted))
      return Status::WriteFailed;

    const uint16_t size = uint16_t(sizeof(Record));
    uint8_t header[kCalibrationHeaderSize] = {detail::kStoreMagic0,     detail::kStoreMagic1,   kVersion,
                                              detail::kStoreUncommitted, uint8_t(size & 0xFF), uint8_t(size >> 8),
                                              uint8_t(sequence & 0xFF), uint8_t(sequence >> 8), 0, 0};
    const uint8_t* src = reinterpret_cast<const uint8_t*>(&rec);
    const uint16_t crc = crc16Ccitt(src, size, crc16Ccitt(header + 4, 4, crc16Ccitt(header, 3)));
    header[8] = uint8_t(crc & 0xFF);
    header[9] = uint8_t(crc >> 8);

    // Pass 0 writes the bytes that differ (header, then payload; the marker stays clear), pass 1
    // reads the whole slot back before committing: a slot that would not validate must never
    // carry the marker, and one read-back loop is less code than re-checking its CRC.
    for (uint8_t pass = 0; pass < 2; ++pass)
      for (uint16_t i = 0; i < slotBytes(); ++i) {
        if (i == 3) continue;
        const uint8_t v = i < kCalibrationHeaderSize ? header[i] : src[i - kCalibrationHeaderSize];
        const uint16_t at = uint16_t(a + i);
        if (storage_.read(at) == v) continue;
        if (pass) return Status::VerifyFailed;
        if (!storage_.write(at, v)) return Status::WriteFailed;
      }

    if (!storage_.write(uint16_t(a + 3), detail::kStoreCommitted)) return Status::WriteFailed;
    if (storage_.read(uint16_t(a + 3)) != detail::kStoreCommitted) return Status::VerifyFailed;
    SlotHeader done;
    done.formatVersion = kVersion;
    done.size = size;
    done.sequence = sequence;
    setInfo(info, target, done);
    return Status::Ok;
  }

  /// Forgets every stored record (load() then says Empty) by clearing both commit markers, the
  /// older slot first so a cut halfway keeps the newest. Returns Ok, WriteFailed or InvalidArgument.
  Status erase() {
    if (!fits()) return Status::InvalidArgument;
    SlotHeader h[2];
    const SlotState s[2] = {inspect(0, h[0]), inspect(1, h[1])};
    const bool bFirst = s[0] != SlotState::Unused && s[1] != SlotState::Unused &&
                        detail::sequenceNewer(h[0].sequence, h[1].sequence);
    const uint8_t order[2] = {uint8_t(bFirst ? 1 : 0), uint8_t(bFirst ? 0 : 1)};
    for (uint8_t k = 0; k < 2; ++k) {
      const uint16_t at = uint16_t(slotAddress(order[k]) + 3);
      if (storage_.read(at) == detail::kStoreCommitted && !storage_.write(at, detail::kStoreUncommitted))
        return Status::WriteFailed;
    }
    return Status::Ok;
  }

  /// What slot 0 (A) or 1 (B) holds, and its header; for diagnostics and reports.
  SlotState slotState(uint8_t slot, CalibrationSlotInfo* info = nullptr) const {
    SlotHeader h;
    const SlotState s = fits() && slot < 2 ? inspect(slot, h) : SlotState::Unused;
    setInfo(info, slot, h);
    return s;
  }

  uint16_t baseAddress() const { return base_; }
  uint16_t slotAddress(uint8_t slot) const { return uint16_t(base_ + (slot ? stride_ : 0)); }

 private:
  struct SlotHeader {
    uint8_t formatVersion = 0;
    uint16_t size = 0;
    uint16_t sequence = 0;
    uint16_t crc = 0;
  };

  uint16_t payloadAddress(uint8_t slot) const { return uint16_t(slotAddress(slot) + kCalibrationHeaderSize); }

  uint16_t read16(uint16_t at) const {
    return uint16_t(storage_.read(at) | (uint16_t(storage_.read(uint16_t(at + 1))) << 8));
  }


  /// Reads the header fields; false if the magic is wrong or the size cannot fit in a slot.
  bool readHeader(uint8_t slot, SlotHeader& h) const {
    const uint16_t a = slotAddress(slot);
    if (storage_.read(a) != detail::kStoreMagic0 || storage_.read(uint16_t(a + 1)) != detail::kStoreMagic1)
      return false;
    h.formatVersion = storage_.read(uint16_t(a + 2));
    h.size = read16(uint16_t(a + 4));
    h.sequence = read16(uint16_t(a + 6));
    h.crc = read16(uint16_t(a + 8));
    return h.formatVersion != 0 && uint32_t(h.size) + kCalibrationHeaderSize <= stride_;
  }

  /// CRC of header bytes 0–2 and 4–7 (the commit marker and the CRC itself are left out) and
  /// of the payload, read from the slot.
  uint16_t slotCrc(uint8_t slot, const SlotHeader& h) const {
    const uint16_t a = slotAddress(slot);
    uint16_t crc = kCrc16Init;
    for (uint16_t i = 0; i < uint16_t(h.size + kCalibrationHeaderSize); ++i)
      if (i != 3 && i != 8 && i != 9) crc = crc16CcittUpdate(crc, storage_.read(uint16_t(a + i)));
    return crc;
  }

  SlotState inspect(uint8_t slot, SlotHeader& h) const {
    h = SlotHeader();
    if (storage_.read(uint16_t(slotAddress(slot) + 3)) != detail::kStoreCommitted) return SlotState::Unused;
    if (!readHeader(slot, h) || slotCrc(slot, h) != h.crc) return SlotState::Corrupt;
    if (h.formatVersion < kVersion) return SlotState::OldVersion;
    if (h.formatVersion > kVersion) return SlotState::NewerVersion;
    return h.size == sizeof(Record) ? SlotState::Valid : SlotState::Corrupt;
  }

  /// Index of the newest slot in state want, or -1.
  static int8_t newest(const SlotState* s, const SlotHeader* h, SlotState want) {
    if (s[0] == want && s[1] == want) return detail::sequenceNewer(h[1].sequence, h[0].sequence) ? 1 : 0;
    if (s[0] == want) return 0;
    if (s[1] == want) return 1;
    return -1;
  }

  static void setInfo(CalibrationSlotInfo* info, uint8_t slot, const SlotHeader& h) {
    if (!info) return;
    info->slot = slot;
    info->sequence = h.sequence;
    info->formatVersion = h.formatVersion;
  }

  Storage& storage_;
  uint16_t base_;
  uint16_t stride_;
};

}  // namespace encoderless

#endif  // ENCODERLESS_CALIB_CALIBRATION_STORE_H
