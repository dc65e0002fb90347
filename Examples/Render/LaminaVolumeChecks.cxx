#include "LaminaVolumeChecks.h"

#include "vtkAbstractArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkPointData.h"

#include <zlib.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace lamina
{
namespace detail
{
uint64_t Multiply(uint64_t a, uint64_t b)
{
  uint64_t r = 0;
  return __builtin_mul_overflow(a, b, &r) ? UINT64_MAX : r;
}

uint64_t Add(uint64_t a, uint64_t b)
{
  uint64_t r = 0;
  return __builtin_add_overflow(a, b, &r) ? UINT64_MAX : r;
}

std::string Count(uint64_t n)
{
  return n == UINT64_MAX ? "more than 18446744073709551615" : std::to_string(n);
}

std::string Plural(uint64_t n, const std::string& one)
{
  return Count(n) + " " + one + (n == 1 ? "" : "s");
}

std::string Trim(const std::string& s)
{
  const size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

std::string Lower(std::string s)
{
  for (char& c : s)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

// The file's first `limit` bytes.
std::string ReadHead(const std::string& path, size_t limit)
{
  std::ifstream file(path, std::ios::binary);
  std::string head(limit, '\0');
  file.read(&head[0], static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(std::max<std::streamsize>(file.gcount(), 0)));
  return head;
}

// `count` sizes (all of them when count is 0) from a list of numbers: each 1 to 2^31 - 1 (VTK's
// extents are ints); false when there are fewer or one is not such a number.
bool ParseSizes(const std::string& text, size_t count, std::vector<uint64_t>& sizes)
{
  std::istringstream list(text);
  std::string word;
  sizes.clear();
  while (list >> word)
  {
    char* end = nullptr;
    const unsigned long long n = std::strtoull(word.c_str(), &end, 10);
    if (*end != '\0' || word[0] == '-' || n < 1 || n > static_cast<unsigned long long>(INT_MAX))
    {
      return false;
    }
    sizes.push_back(n);
  }
  return sizes.size() == count;
}

std::string Directory(const std::string& path)
{
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string Resolve(const std::string& headerPath, const std::string& name)
{
  return !name.empty() && name[0] == '/' ? name : Directory(headerPath) + name;
}

// How many bytes the zlib or gzip streams in `path` from `offset` inflate to, counted until
// `enough` (a concatenated .gz, one gzip member after another, is counted whole).
uint64_t InflatedBytes(const std::string& path, uint64_t offset, uint64_t enough)
{
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  z_stream z{};
  if (!in.good() || inflateInit2(&z, 15 + 32) != Z_OK) // 15 + 32: a zlib or a gzip header
  {
    return 0;
  }
  std::vector<unsigned char> input(1 << 16), output(1 << 16);
  auto refill = [&]()
  {
    in.read(reinterpret_cast<char*>(input.data()), static_cast<std::streamsize>(input.size()));
    z.next_in = input.data();
    z.avail_in = static_cast<uInt>(std::max<std::streamsize>(in.gcount(), 0));
    return z.avail_in > 0;
  };
  uint64_t total = 0;
  while (total < enough && (z.avail_in > 0 || refill()))
  {
    z.next_out = output.data();
    z.avail_out = static_cast<uInt>(output.size());
    const int status = inflate(&z, Z_NO_FLUSH);
    total += output.size() - z.avail_out;
    if (status == Z_STREAM_END)
    {
      if ((z.avail_in == 0 && !refill()) || z.avail_in < 2 || z.next_in[0] != 0x1f ||
        z.next_in[1] != 0x8b)
      {
        break; // no gzip member follows
      }
      inflateReset(&z);
    }
    else if (status != Z_OK && !(status == Z_BUF_ERROR && z.avail_in == 0))
    {
      break; // corrupt: what inflated so far is what there is
    }
  }
  inflateEnd(&z);
  return total;
}

bool IsGzip(const std::string& path)
{
  const std::string head = ReadHead(path, 2);
  return head.size() == 2 && static_cast<unsigned char>(head[0]) == 0x1f &&
    static_cast<unsigned char>(head[1]) == 0x8b;
}

// The data a promise finds: "the file holds 1000 bytes after its 145-byte header".
std::string Holds(const DataPromise& p, uint64_t count, const std::string& unit)
{
  return p.Holder + " holds " + Plural(count, unit) + p.Where;
}
}

namespace
{
using namespace detail;

// Raw bytes: the data's bytes must be in the file.
bool CheckRaw(const DataPromise& p, const std::string& what, std::string& error)
{
  const int64_t size = FileBytes(p.DataFile);
  const uint64_t file = size < 0 ? 0 : static_cast<uint64_t>(size);
  const uint64_t available = p.AtEnd ? file : (file > p.Offset ? file - p.Offset : 0);
  if (p.Bytes() <= available)
  {
    return true;
  }
  error = what + ": truncated: " + p.Subject + " promises " + p.Describe() + " of data, but " +
    Holds(p, available);
  return false;
}

// Numbers as text: each takes a character and a separator at least.
bool CheckText(const DataPromise& p, const std::string& what, std::string& error)
{
  const int64_t size = FileBytes(p.DataFile);
  const uint64_t file = size < 0 ? 0 : static_cast<uint64_t>(size);
  const uint64_t available = file > p.Offset ? file - p.Offset : 0;
  const uint64_t values = Multiply(p.Values(), p.Components);
  const uint64_t twice = Multiply(values, 2);
  const uint64_t least = twice == UINT64_MAX ? UINT64_MAX : twice - 1;
  if (least <= available)
  {
    return true;
  }
  error = what + ": truncated: " + p.Subject + " promises " + p.Describe() + " of data as " +
    Plural(values, "number") + " in text, which take " + Count(least) + " bytes or more, but " +
    Holds(p, available);
  return false;
}

// Base64: 4 characters for every 3 bytes of the block header and the data, encoded together.
bool CheckBase64(const DataPromise& p, const std::string& what, std::string& error)
{
  const uint64_t encoded = Add(p.Prefix, p.Bytes());
  const uint64_t least = encoded == UINT64_MAX ? UINT64_MAX : Multiply((encoded + 2) / 3, 4);
  if (least <= p.Available)
  {
    return true;
  }
  error = what + ": truncated: " + p.Subject + " promises " + p.Describe() + " of data (" +
    Count(least) + " base64 characters with its " + Count(p.Prefix) + "-byte header), but " +
    Holds(p, p.Available, "base64 character");
  return false;
}

// Compressed data: the streams must inflate to the header's bytes and the data's.
bool CheckDeflate(const DataPromise& p, const std::string& what, std::string& error)
{
  const uint64_t needed = Add(p.Skip, p.Bytes());
  const uint64_t inflated = InflatedBytes(p.DataFile, p.Offset, needed);
  if (inflated >= needed)
  {
    return true;
  }
  const int64_t size = FileBytes(p.DataFile);
  const uint64_t compressed =
    size < 0 || static_cast<uint64_t>(size) < p.Offset ? 0 : static_cast<uint64_t>(size) - p.Offset;
  error = what + ": truncated: " + p.Subject + " promises " + p.Describe() + " of data, but " +
    p.Holder + " holds " + Plural(compressed, "byte") + " of compressed data" + p.Where +
    ", which inflate to " + Plural(inflated > p.Skip ? inflated - p.Skip : 0, "byte") +
    (p.Skip > 0 ? " after its " + Count(p.Skip) + "-byte header" : std::string());
  return false;
}

uint64_t Product(const std::vector<uint64_t>& sizes)
{
  uint64_t n = 1;
  for (uint64_t s : sizes)
  {
    n = Multiply(n, s);
  }
  return n;
}
}

using namespace detail;

//------------------------------------------------------------------------------
uint64_t DataPromise::Values() const
{
  return Product(this->Shape);
}

uint64_t DataPromise::Bytes() const
{
  return Multiply(Multiply(this->Values(), this->Components), this->TypeSize);
}

std::string DataPromise::Describe() const
{
  std::string shape;
  for (uint64_t s : this->Shape)
  {
    shape += (shape.empty() ? "" : " x ") + std::to_string(s);
  }
  return shape + " " + this->Unit + " x " + Plural(this->Components, "component") + " x " +
    Plural(this->TypeSize, "byte") + " (" + this->TypeName + ") = " + Plural(this->Bytes(), "byte");
}

//------------------------------------------------------------------------------
uint64_t VolumeByteLimit()
{
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || size <= 0)
  {
    return uint64_t(1) << 32; // 4 GiB when the machine does not say
  }
  return Multiply(static_cast<uint64_t>(pages), static_cast<uint64_t>(size)) / 2;
}

int64_t FileBytes(const std::string& path)
{
  struct stat s;
  if (::stat(path.c_str(), &s) != 0 || !S_ISREG(s.st_mode))
  {
    return -1;
  }
  return static_cast<int64_t>(s.st_size);
}

//------------------------------------------------------------------------------
std::string Promised(const std::vector<DataPromise>& promises)
{
  if (promises.size() == 1)
  {
    return promises.front().Subject + " promises " + promises.front().Describe() + " of data";
  }
  uint64_t total = 0;
  for (const DataPromise& p : promises)
  {
    total = Add(total, p.Bytes());
  }
  return "its arrays promise " + Plural(total, "byte") + " of data";
}

std::string HeldBy(const DataPromise& p)
{
  const int64_t size = FileBytes(p.DataFile);
  const uint64_t file = size < 0 ? 0 : static_cast<uint64_t>(size);
  return Holds(p, p.AtEnd ? file : file - std::min(file, p.Offset));
}

//------------------------------------------------------------------------------
bool CheckPromises(
  const std::vector<DataPromise>& promises, const std::string& what, std::string& error)
{
  // The exact checks that cost nothing first, then the memory limit (before inflating).
  uint64_t total = 0;
  for (const DataPromise& p : promises)
  {
    const bool ok = p.Encoding == DataPromise::Raw ? CheckRaw(p, what, error)
      : p.Encoding == DataPromise::Text            ? CheckText(p, what, error)
      : p.Encoding == DataPromise::Base64          ? CheckBase64(p, what, error)
                                                   : true;
    if (!ok)
    {
      return false;
    }
    total = Add(total, p.Bytes());
  }
  const uint64_t limit = VolumeByteLimit();
  if (total > limit)
  {
    error = what + ": too large: " + Promised(promises) +
      ", more than lamina-render reads (half this machine's memory: " + Plural(limit, "byte") +
      "); " + HeldBy(promises.front());
    return false;
  }
  for (const DataPromise& p : promises)
  {
    if (p.Encoding == DataPromise::Deflate && !CheckDeflate(p, what, error))
    {
      return false;
    }
  }
  return true;
}

//------------------------------------------------------------------------------
bool CheckReadVolume(vtkImageData* image, const std::vector<DataPromise>& promises,
  const std::string& what, std::string& error)
{
  int dims[3];
  image->GetDimensions(dims);
  const std::string shape =
    std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " + std::to_string(dims[2]);
  struct Side
  {
    vtkDataSetAttributes* Data;
    vtkIdType Count;
    const char* Unit;
  };
  for (const Side& side : { Side{ image->GetPointData(), image->GetNumberOfPoints(), "points" },
         Side{ image->GetCellData(), image->GetNumberOfCells(), "cells" } })
  {
    for (int i = 0; i < side.Data->GetNumberOfArrays(); ++i)
    {
      vtkAbstractArray* array = side.Data->GetAbstractArray(i);
      if (array && array->GetNumberOfTuples() != side.Count)
      {
        error = what + ": truncated or corrupt: the array '" +
          (array->GetName() ? array->GetName() : "") + "' holds " +
          Plural(static_cast<uint64_t>(array->GetNumberOfTuples()), "tuple") + " for the " +
          std::to_string(side.Count) + " " + side.Unit + " of its " + shape + " extent";
        return false;
      }
    }
  }
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  scalars = scalars ? scalars : image->GetCellData()->GetScalars();
  const bool exact =
    std::all_of(promises.begin(), promises.end(), [](const DataPromise& p) { return p.Exact; });
  if (!scalars || promises.empty() || !exact)
  {
    return true;
  }
  // No value of the scalars from anywhere but the file: no more of them than it promises.
  uint64_t promised = 0;
  for (const DataPromise& p : promises)
  {
    promised = Add(promised, Multiply(p.Values(), p.Components));
  }
  const uint64_t values = Multiply(static_cast<uint64_t>(scalars->GetNumberOfTuples()),
    static_cast<uint64_t>(scalars->GetNumberOfComponents()));
  if (values > promised)
  {
    error = what + ": corrupt: the reader made " + Plural(values, "value") + " of " + shape +
      " points from a header promising " + Count(promised);
    return false;
  }
  return true;
}
}
