// What a volume file's header promises, checked against what the file holds, before VTK's readers
// allocate for it, and what a reader produced, checked against the promise, after they read.
// VTK 9.1's readers trust their headers: a header promising more data than the file holds reads
// garbage or a half-filled array (MetaIO, vtkImageReader, raw and base64 XML data), and one
// promising more than memory holds aborts on std::bad_alloc.
#ifndef LaminaVolumeChecks_h
#define LaminaVolumeChecks_h

#include <cstdint>
#include <string>
#include <vector>

class vtkImageData;
class vtkNIFTIImageReader;
class vtkXMLImageDataReader;

namespace lamina
{
/// One block of voxel data a header promises, and where it lies.
struct DataPromise
{
  enum EncodingKind
  {
    Raw,     ///< the bytes themselves, in DataFile from Offset
    Deflate, ///< zlib or gzip streams, in DataFile from Offset; Skip bytes inflate before the data
    Text,    ///< numbers as text, in DataFile from Offset: at least 2 bytes a value
    Base64,  ///< base64 characters (Available of them), the header's Prefix bytes first
    Counted  ///< checked as the header is read, or by the reader: counted against the limit only
  };
  std::string Subject = "the header"; ///< who promises ("the header", "array 's' of piece 0")
  std::vector<uint64_t> Shape;        ///< the sizes, as the header lists them
  std::string Unit = "points";        ///< what Shape counts: points, cells, values
  uint64_t Components = 1;
  uint64_t TypeSize = 1;
  std::string TypeName; ///< the format's own name for the type (MET_FLOAT, float, Float32)
  EncodingKind Encoding = Raw;
  std::string DataFile;   ///< the file holding the data (the header's file, or a detached one)
  uint64_t Offset = 0;    ///< where the data begin in DataFile
  bool AtEnd = false;     ///< Raw only: the data end DataFile (Offset is then unknown)
  uint64_t Skip = 0;      ///< Deflate only: inflated bytes before the data (.nii.gz's header)
  uint64_t Prefix = 0;    ///< Base64 only: bytes encoded before the data (the block header)
  uint64_t Available = 0; ///< Base64 only: the base64 characters there
  std::string Holder = "the file"; ///< who holds the data, for messages ("its data file 'x'")
  std::string Where;               ///< where, for messages (" after its 145-byte header")
  bool Exact = true; ///< false: a lower bound (a byte a value), against the memory limit only

  /// Shape's product: the number of points, cells or values (UINT64_MAX when it overflows).
  uint64_t Values() const;
  /// Values() x Components x TypeSize (UINT64_MAX when it overflows).
  uint64_t Bytes() const;
  /// "64 x 64 x 64 points x 1 component x 4 bytes (MET_FLOAT) = 1048576 bytes"
  std::string Describe() const;
};

/**
 * The most bytes of voxel data ReadVolume takes from one file: half this machine's physical
 * memory (the renderers hold a copy, a texture or a float volume, besides the data).
 */
uint64_t VolumeByteLimit();

/// The size of a file in bytes, or -1 when it cannot be read.
int64_t FileBytes(const std::string& path);

/**
 * Header checks, before a reader is made. Each parses what lamina-render needs of the header
 * (refusing a header VTK 9.1's reader mishandles: an over-long MetaIO key, a NRRD header
 * without an end, no sizes, a missing detached data file) and appends what it promises.
 * `what` names the input in a message ("input 'path'"); false with the message in `error`.
 */
bool ReadMetaImageHeader(const std::string& path, const std::string& what,
  std::vector<DataPromise>& promises, std::string& error);
bool ReadNrrdHeader(const std::string& path, const std::string& what,
  std::vector<DataPromise>& promises, std::string& error);
bool ReadLegacyHeader(const std::string& path, const std::string& what,
  std::vector<DataPromise>& promises, std::string& error);
/// A NIfTI header's datatype must be one VTK 9.1's reader knows (it reads past its table
/// otherwise).
bool CheckNIFTIDataType(const std::string& path, const std::string& what, std::string& error);

/// Checks after the reader's own header pass (UpdateInformation), from what the reader parsed
/// (ReadXMLImageHeader is in LaminaVolumeXML.cxx).
bool ReadNIFTIHeader(vtkNIFTIImageReader* reader, const std::string& path, const std::string& what,
  std::vector<DataPromise>& promises, std::string& error);
bool ReadXMLImageHeader(vtkXMLImageDataReader* reader, const std::string& path,
  const std::string& what, std::vector<DataPromise>& promises, std::string& error);

/**
 * Every promise against the data its file holds (raw bytes after the header or in the data
 * file, the bytes compressed data inflate to, base64 characters, at least 2 bytes a text value),
 * and their sum against VolumeByteLimit(). False with a message naming `what`, the promise
 * (sizes x components x type size = bytes) and what the file holds.
 */
bool CheckPromises(
  const std::vector<DataPromise>& promises, const std::string& what, std::string& error);

/// "the header promises 64 x 64 x 64 points x ... = 1048576 bytes of data" (the sum of several).
std::string Promised(const std::vector<DataPromise>& promises);
/// "the file holds 1000 bytes after its 145-byte header": what is there for the promise.
std::string HeldBy(const DataPromise& promise);

/**
 * After reading: every point array has a tuple for every point, every cell array one for every
 * cell, and the point or cell scalars hold no more values than the (exact) promises (so no value
 * of them came from anywhere but the file).
 */
bool CheckReadVolume(vtkImageData* image, const std::vector<DataPromise>& promises,
  const std::string& what, std::string& error);

/// What LaminaVolumeChecks.cxx and LaminaVolumeHeaders.cxx share.
namespace detail
{
uint64_t Multiply(uint64_t a, uint64_t b); ///< UINT64_MAX when it overflows
uint64_t Add(uint64_t a, uint64_t b);      ///< UINT64_MAX when it overflows
std::string Count(uint64_t n);             ///< "more than 18446744073709551615" for UINT64_MAX
std::string Plural(uint64_t n, const std::string& one); ///< "1 byte", "4 bytes"
std::string Trim(const std::string& s);
std::string Lower(std::string s);
std::string ReadHead(const std::string& path, size_t limit); ///< the file's first bytes
/// Exactly `count` sizes of 1 to 2^31 - 1 (VTK's extents are ints) in a list of numbers.
bool ParseSizes(const std::string& text, size_t count, std::vector<uint64_t>& sizes);
/// A data file's name, relative to the header's folder unless absolute.
std::string Resolve(const std::string& headerPath, const std::string& name);
bool IsGzip(const std::string& path);
/// "the file holds 1000 bytes after its 145-byte header"
std::string Holds(const DataPromise& p, uint64_t count, const std::string& unit = "byte");
/// The bytes the zlib or gzip streams in `path` from `offset` inflate to, counted to `enough`.
uint64_t InflatedBytes(const std::string& path, uint64_t offset, uint64_t enough);
}
}

#endif
