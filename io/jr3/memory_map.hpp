#pragma once
// The JR3 receiver's sensor data area, as the public Linux comedi `jr3_pci` driver documents
// it (BRIEF "JR3 receiver memory map"). This is the one place that names offsets, command
// codes and status bits; everything else refers to these names.
//
// Word addressing: offsets are 16-bit DSP words from the start of a sensor's data area. On the
// PCI card each word sits on a 32-bit boundary (the DSP's 16 bits are the low half of a 32-bit
// bus word), and the simulated DSP uses the very same layout in POSIX shared memory, so one
// reader serves both mappings. A data area is kDataAreaWords slots of 32 bits.
//
// Scaling: decoupled and filtered data, offsets, peaks and rates are signed 16-bit counts with
// ±16384 = the channel's full scale (full_scale words are in the sensor's units: lb, lb·in).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

namespace rac::jr3 {

/// A wrench in the sensor's factory units, ordered fx fy fz [lb], mx my mz [lb·in].
using Wrench = Eigen::Matrix<double, 6, 1>;
/// A 6×6 linear map of wrenches (decoupling, coordinate transforms).
using WrenchMatrix = Eigen::Matrix<double, 6, 6>;

/// Counts that represent one full scale.
constexpr double kCountsPerFullScale = 16384.0;
/// Channels of a force_array: fx fy fz mx my mz and the two vector magnitudes v1 v2.
constexpr int kForceArrayChannels = 8;
constexpr int kAxes = 6;
/// Filters: 0 = decoupled unfiltered, 1..6 = the low-pass cascade.
constexpr int kFilterCount = 7;
/// Sample rate of the DSP's decoupled data [Hz].
constexpr double kSampleRateHz = 8000.0;

/// Word offsets into the data area (BRIEF / comedi jr3_pci.h).
namespace offset {
constexpr std::uint32_t kRawChannels = 0x0000;       // 16 × {raw_time, raw_data, reserved[2]}
constexpr std::uint32_t kDefaultFullScale = 0x0068;  // six_axis_array (fx..mz)
constexpr std::uint32_t kLoadEnvelopeNum = 0x006f;
constexpr std::uint32_t kMinFullScale = 0x0070;  // six_axis_array
constexpr std::uint32_t kTransformNum = 0x0077;
constexpr std::uint32_t kMaxFullScale = 0x0078;  // six_axis_array
constexpr std::uint32_t kPeakAddress = 0x007f;
constexpr std::uint32_t kFullScale = 0x0080;  // fx fy fz mx my mz v1 v2
constexpr std::uint32_t kOffsets = 0x0088;    // fx fy fz mx my mz
constexpr std::uint32_t kOffsetNum = 0x008e;
constexpr std::uint32_t kVectAxes = 0x008f;
constexpr std::uint32_t kFilter0 = 0x0090;  // filter k at kFilter0 + 8k
constexpr std::uint32_t kRateData = 0x00c8;
constexpr std::uint32_t kMinimumData = 0x00d0;
constexpr std::uint32_t kMaximumData = 0x00d8;
constexpr std::uint32_t kNearSatValue = 0x00e0;
constexpr std::uint32_t kSatValue = 0x00e1;
constexpr std::uint32_t kRateAddress = 0x00e2;
constexpr std::uint32_t kRateDivisor = 0x00e3;
constexpr std::uint32_t kRateCount = 0x00e4;
constexpr std::uint32_t kCommandWord2 = 0x00e5;
constexpr std::uint32_t kCommandWord1 = 0x00e6;
constexpr std::uint32_t kCommandWord0 = 0x00e7;
constexpr std::uint32_t kCount1 = 0x00e8;  // count k at kCount1 + (k - 1), k = 1..6
constexpr std::uint32_t kErrorCount = 0x00ee;
constexpr std::uint32_t kCountX = 0x00ef;
constexpr std::uint32_t kWarnings = 0x00f0;
constexpr std::uint32_t kErrors = 0x00f1;
constexpr std::uint32_t kThresholdBits = 0x00f2;
constexpr std::uint32_t kSerialNo = 0x00f8;
constexpr std::uint32_t kModelNo = 0x00f9;
constexpr std::uint32_t kUnits = 0x00fc;
constexpr std::uint32_t kLoadEnvelopes = 0x0100;  // 16 × 16 words
constexpr std::uint32_t kTransforms = 0x0200;     // 16 × 16 words

/// The emulator's update sequence word (raw_channels[0].reserved[0]; always 0 on the card).
/// The real DSP is never pre-empted while it writes a sample; the emulator is a user-space
/// process that can be. It makes this word odd while it writes and even when done, so the
/// reader's count1 before/after check also catches a writer stalled mid-update. On hardware
/// the word stays 0 and only the count1 check applies.
constexpr std::uint32_t kEmulatorUpdateSeq = 0x0002;

constexpr std::uint32_t filter(int k) { return kFilter0 + 8u * static_cast<std::uint32_t>(k); }
constexpr std::uint32_t count(int k) { return kCount1 + static_cast<std::uint32_t>(k - 1); }
constexpr std::uint32_t raw_data(int channel) {
  return 4u * static_cast<std::uint32_t>(channel) + 1u;
}
constexpr std::uint32_t transform(int n) {
  return kTransforms + 16u * static_cast<std::uint32_t>(n);
}
constexpr std::uint32_t load_envelope(int n) {
  return kLoadEnvelopes + 16u * static_cast<std::uint32_t>(n);
}
}  // namespace offset

/// Words in one sensor's data area (through the end of transforms[15]).
constexpr std::size_t kDataAreaWords = 0x0300;
/// Bytes of one data area: every 16-bit word on a 32-bit boundary.
constexpr std::size_t kDataAreaBytes = kDataAreaWords * sizeof(std::uint32_t);
/// On the PCI card: bytes per sensor block, and the data area's byte offset inside a block
/// (comedi jr3_pci.h: struct jr3_block { u32 program_lo[0x4000]; struct jr3_sensor sensor; ..}).
constexpr std::size_t kPciSensorBlockBytes = 0x80000;
constexpr std::size_t kPciDataAreaOffset = 0x10000;

/// Command codes written to command_word0 (the DSP writes 0 when done, negative on error).
/// The low byte of the "use" commands carries the transform or offset set number.
enum class Command : std::uint16_t {
  kNone = 0x0000,
  kUseTransform = 0x0500,   // + n, n = 0..15
  kUseOffsetSet = 0x0600,   // + n, n = 0..15
  kSetOffsets = 0x0700,     // take offsets[] as written by the host
  kResetOffsets = 0x0800,   // tare: offsets := current reading, so outputs read 0
  kSetFullScales = 0x0A00,  // take full_scale[] as written by the host (checked vs min/max)
  kResetPeaks = 0x0B00,     // min/max peaks := the current data at peak_address (project's code)
};
constexpr std::uint16_t command_code(Command c, int n = 0) {
  return static_cast<std::uint16_t>(static_cast<std::uint16_t>(c) + static_cast<std::uint16_t>(n));
}

/// warnings word: near saturation per axis.
namespace warning {
constexpr std::uint16_t kNearSatFx = 0x0001;  // fx..mz = 0x0001 << axis
constexpr std::uint16_t kNearSatAll = 0x003f;
}  // namespace warning

/// errors word.
namespace error {
constexpr std::uint16_t kSatFx = 0x0001;  // fx..mz saturated = 0x0001 << axis
constexpr std::uint16_t kSatAll = 0x003f;
constexpr std::uint16_t kMemory = 0x0400;
constexpr std::uint16_t kSensorChange = 0x0800;
constexpr std::uint16_t kBusy = 0x1000;
constexpr std::uint16_t kCalibrationCrc = 0x2000;
constexpr std::uint16_t kWatchdog2 = 0x4000;
constexpr std::uint16_t kWatchdog = 0x8000;
/// Bits that make a reading untrustworthy (busy only means a command is in progress).
constexpr std::uint16_t kFaultMask =
    kSatAll | kMemory | kSensorChange | kCalibrationCrc | kWatchdog2 | kWatchdog;
}  // namespace error

/// Transform link types (transforms[n].link[i].type); amount units are the project's choice
/// since the card's are not public: translations in mils (0.001 in, BRIEF's distance unit),
/// rotations in hundredths of a degree, negate = bit mask of axes (bit 0 fx .. bit 5 mz).
enum class LinkType : std::uint16_t {
  kEnd = 0,
  kTranslateX = 1,
  kTranslateY = 2,
  kTranslateZ = 3,
  kRotateX = 4,
  kRotateY = 5,
  kRotateZ = 6,
  kNegate = 7,
};
constexpr int kMaxLinks = 8;
constexpr double kMilsPerInch = 1000.0;
constexpr double kRotationUnitsPerDegree = 100.0;

/// Load envelope layout (16 words): latch_bits, number_of_ge_thresholds,
/// number_of_le_thresholds, 4 × {data_address, threshold, bit_pattern}, reserved.
namespace envelope {
constexpr std::uint32_t kLatchBits = 0;
constexpr std::uint32_t kNumberGe = 1;
constexpr std::uint32_t kNumberLe = 2;
constexpr std::uint32_t kThresholds = 3;  // threshold i at kThresholds + 3i
constexpr int kMaxThresholds = 4;
}  // namespace envelope

/// units word value for lb, lb·in, mils.
constexpr std::uint16_t kUnitsLbInLbMils = 0;

}  // namespace rac::jr3
