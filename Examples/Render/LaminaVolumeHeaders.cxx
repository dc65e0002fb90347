// The header readers of LaminaVolumeChecks.h: what each format's header promises, and where
// its data lie.
#include "LaminaVolumeChecks.h"

#include "vtkAbstractArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkNIFTIImageHeader.h"
#include "vtkNIFTIImageReader.h"
#include "vtkSetGet.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

namespace lamina
{
using namespace detail;

//------------------------------------------------------------------------------
bool CheckNIFTIDataType(const std::string& path, const std::string& what, std::string& error)
{
  // VTK 9.1's reader looks the datatype up in a table whose loop never ends short of a match,
  // reading past it for a datatype it does not know (found by the fuzz harness: SIGBUS).
  static const int known[] = { 2, 4, 8, 16, 32, 64, 128, 256, 512, 768, 1024, 1280, 1792, 2304 };
  unsigned char header[540] = {};
  gzFile file = gzopen(path.c_str(), "rb"); // reads uncompressed files as they are
  const int got = file ? gzread(file, header, sizeof header) : 0;
  if (file)
  {
    gzclose(file);
  }
  auto word = [&](int at, int bytes, bool swap)
  {
    long v = 0;
    for (int i = 0; i < bytes; ++i)
    {
      v = (v << 8) | header[at + (swap ? i : bytes - 1 - i)];
    }
    return bytes == 2 ? static_cast<long>(static_cast<int16_t>(v)) : v;
  };
  // sizeof_hdr: 348 (NIfTI-1, Analyze 7.5) or 540 (NIfTI-2), in either byte order.
  const bool swap = word(0, 4, false) != 348 && word(0, 4, false) != 540;
  const long size = word(0, 4, swap);
  const long type = word(size == 540 ? 12 : 70, 2, swap);
  if (got < (size == 540 ? 540 : 348) || (size != 348 && size != 540) ||
    std::find(std::begin(known), std::end(known), type) == std::end(known))
  {
    error = what + ": not a NIfTI file lamina-render reads (datatype " + std::to_string(type) +
      " is not one VTK's reader knows)";
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
bool ReadNIFTIHeader(vtkNIFTIImageReader* reader, const std::string& path, const std::string& what,
  std::vector<DataPromise>& promises, std::string& error)
{
  vtkNIFTIImageHeader* header = reader->GetNIFTIHeader();
  vtkInformation* info = reader->GetOutputInformation(0);
  if (!header || !info || !info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    return true; // nothing parsed: the reader reports it
  }
  const vtkTypeInt64 rank = std::min<vtkTypeInt64>(header->GetDim(0), 7);
  for (int i = 1; i <= rank; ++i)
  {
    if (header->GetDim(i) > INT_MAX || header->GetDim(i) < 0)
    {
      error = what + ": not a NIfTI file lamina-render reads (dimension " + std::to_string(i) +
        " is " + std::to_string(header->GetDim(i)) + ", beyond 0 to 2^31 - 1)";
      return false;
    }
  }
  if (header->GetVoxOffset() < 0)
  {
    error = what + ": not a NIfTI file (a negative vox_offset)";
    return false;
  }
  int extent[6];
  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  DataPromise p;
  for (int axis = 0; axis < 3; ++axis)
  {
    if (extent[2 * axis + 1] < extent[2 * axis])
    {
      // Reported here, before Update(): VTK 9.1's reader allocates the empty extent and still
      // reads the header's rows into it (found by the fuzz harness: a write to address 0).
      error = what + ": an empty volume (the NIfTI header's dimension " + std::to_string(axis + 1) +
        " is " + std::to_string(header->GetDim(axis + 1)) + ")";
      return false;
    }
    p.Shape.push_back(static_cast<uint64_t>(extent[2 * axis + 1] - extent[2 * axis]) + 1);
  }
  const int type = vtkImageData::GetScalarType(info);
  p.Components =
    static_cast<uint64_t>(std::max(vtkImageData::GetNumberOfScalarComponents(info), 1));
  p.TypeSize = static_cast<uint64_t>(std::max(vtkAbstractArray::GetDataTypeSize(type), 1));
  p.TypeName = vtkImageScalarTypeNameMacro(type);
  p.DataFile = path;
  const uint64_t offset = static_cast<uint64_t>(header->GetVoxOffset());
  if (IsGzip(path))
  {
    p.Encoding = DataPromise::Deflate;
    p.Skip = offset;
  }
  else
  {
    p.Offset = offset;
    p.Where = " after its " + std::to_string(offset) + "-byte header";
  }
  promises.push_back(p);
  return true;
}

//------------------------------------------------------------------------------
namespace
{
// A MetaImage header: "Key = value" lines, ending with the ElementDataFile line.
struct MetaHeader
{
  std::map<std::string, std::string> Fields;
  uint64_t DataAt = 0;  // where LOCAL data begin: after the ElementDataFile line
  std::string Repeated; // the first key given twice (MetaIO and this parser might differ on it)
};

bool ParseMetaHeader(
  const std::string& path, const std::string& what, MetaHeader& header, std::string& error)
{
  // VTK 9.1's MetaIO copies every header key into a 255-character buffer without a bound, and
  // overflows it on a longer key (found by the fuzz harness): keys (the text before each '=',
  // across line ends) must be short.
  const std::string head = ReadHead(path, 65536);
  size_t at = 0;
  while (at < head.size())
  {
    const size_t eq = head.find('=', at);
    if ((eq == std::string::npos ? head.size() : eq) - at > 200)
    {
      error = what + ": not a MetaImage file (a header key is longer than 200 characters)";
      return false;
    }
    if (eq == std::string::npos)
    {
      break;
    }
    const size_t end = head.find('\n', eq);
    const std::string key = Trim(head.substr(at, eq - at));
    if (header.Fields.count(key) && header.Repeated.empty())
    {
      header.Repeated = key;
    }
    header.Fields[key] = Trim(head.substr(eq + 1, end == std::string::npos ? end : end - eq - 1));
    at = end == std::string::npos ? head.size() : end + 1;
    if (key == "ElementDataFile")
    {
      header.DataAt = at;
      return true; // the data (or its file's name) follow
    }
  }
  error = what + ": not a MetaImage file lamina-render reads (no ElementDataFile line in its " +
    "first 64 KiB)";
  return false;
}

// MetaIO's element types and their sizes (MET_ValueTypeSize); "_ARRAY" types the same.
uint64_t MetaTypeSize(std::string type)
{
  static const std::map<std::string, uint64_t> sizes = { { "MET_ASCII_CHAR", 1 }, { "MET_CHAR", 1 },
    { "MET_UCHAR", 1 }, { "MET_SHORT", 2 }, { "MET_USHORT", 2 }, { "MET_INT", 4 },
    { "MET_UINT", 4 }, { "MET_LONG", 4 }, { "MET_ULONG", 4 }, { "MET_LONG_LONG", 8 },
    { "MET_ULONG_LONG", 8 }, { "MET_FLOAT", 4 }, { "MET_DOUBLE", 8 }, { "MET_FLOAT_MATRIX", 4 } };
  const std::string suffix = "_ARRAY";
  if (type.size() > suffix.size() &&
    type.compare(type.size() - suffix.size(), suffix.size(), suffix) == 0)
  {
    type.resize(type.size() - suffix.size());
  }
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

// The first `n` words of a list (MetaIO reads NDims values of DimSize, and no more).
std::string FirstWords(const std::string& text, int n)
{
  std::istringstream list(text);
  std::string word, words;
  for (int i = 0; i < n && list >> word; ++i)
  {
    words += word + " ";
  }
  return words;
}

bool MetaTrue(const std::string& value)
{
  return !value.empty() && (value[0] == 'T' || value[0] == 't' || value[0] == '1');
}
}

bool ReadMetaImageHeader(const std::string& path, const std::string& what,
  std::vector<DataPromise>& promises, std::string& error)
{
  MetaHeader header;
  if (!ParseMetaHeader(path, what, header, error))
  {
    return false;
  }
  if (!header.Repeated.empty())
  {
    error = what + ": not a MetaImage file lamina-render reads (its header gives " +
      header.Repeated + " twice)";
    return false;
  }
  auto& f = header.Fields;
  const int rank = std::atoi(f["NDims"].c_str());
  DataPromise p;
  p.TypeName = f["ElementType"];
  p.TypeSize = MetaTypeSize(p.TypeName);
  const std::string channels =
    f.count("ElementNumberOfChannels") ? f["ElementNumberOfChannels"] : "1";
  std::vector<uint64_t> components;
  if (rank < 1 || rank > 10 ||
    !ParseSizes(FirstWords(f["DimSize"], rank), static_cast<size_t>(rank), p.Shape) ||
    p.TypeSize == 0 || !ParseSizes(channels, 1, components))
  {
    error = what + ": not a MetaImage file lamina-render reads (it needs NDims of 1 to 10, as " +
      "many DimSize values of 1 to 2^31 - 1, a known ElementType, ElementNumberOfChannels of 1 or "
      "more)";
    return false;
  }
  p.Components = components[0];
  const std::string file = f["ElementDataFile"];
  const long long skip = std::atoll(f["HeaderSize"].c_str());
  p.DataFile = path;
  if (Lower(file) == "local")
  {
    p.Offset = skip > 0 ? static_cast<uint64_t>(skip) : header.DataAt;
    p.Where = " after its " + std::to_string(p.Offset) + "-byte header";
  }
  else if (file.rfind("LIST", 0) == 0 || file.find('%') != std::string::npos)
  {
    error = what + ": a MetaImage data file list or pattern is not read (one data file only)";
    return false;
  }
  else
  {
    // MetaIO opens the named file, or the same name with .gz or .Z (then compressed).
    p.DataFile = Resolve(path, file);
    for (const char* ext : { ".gz", ".Z" })
    {
      if (FileBytes(p.DataFile) < 0 && FileBytes(Resolve(path, file) + ext) >= 0)
      {
        p.DataFile = Resolve(path, file) + ext;
        f["CompressedData"] = "True";
      }
    }
    if (FileBytes(p.DataFile) < 0)
    {
      error = what + ": its MetaImage data file '" + p.DataFile + "' cannot be read";
      return false;
    }
    p.Offset = skip > 0 ? static_cast<uint64_t>(skip) : 0;
    p.Holder = "its data file '" + p.DataFile + "'";
    p.Where = skip > 0 ? " after byte " + std::to_string(skip) : std::string();
  }
  p.AtEnd = skip == -1;
  if (MetaTrue(f["CompressedData"]))
  {
    // MetaIO allocates the compressed size the header gives: it must be in the file.
    p.Encoding = DataPromise::Deflate;
    const uint64_t compressed = std::strtoull(f["CompressedDataSize"].c_str(), nullptr, 10);
    const int64_t size = FileBytes(p.DataFile);
    const uint64_t there = size > 0 && static_cast<uint64_t>(size) > p.Offset ? size - p.Offset : 0;
    if (compressed > there)
    {
      error = what + ": truncated: CompressedDataSize promises " + Plural(compressed, "byte") +
        " of compressed data, but " + Holds(p, there);
      return false;
    }
  }
  else if (f.count("BinaryData") && !MetaTrue(f["BinaryData"]))
  {
    p.Encoding = DataPromise::Text;
  }
  promises.push_back(p);
  return true;
}

//------------------------------------------------------------------------------
namespace
{
// The header VTK 9.1's vtkNrrdReader parses: the file's first 4 MB up to the first NUL byte, cut
// after the first blank line ("\n\n" or "\n\r\n"); false when it does not end with a line end.
// (The reader loops forever unless every getline() of its header loop can end: found by the
// fuzz harness, a NUL in the first line; a header ending without a line end.)
bool NrrdHeaderText(const std::string& path, std::string& head)
{
  head = ReadHead(path, 0x400000 - 1);
  head.resize(std::min(head.size(), head.find('\0')));
  for (size_t at = head.find('\n', 1); at != std::string::npos; at = head.find('\n', at + 1))
  {
    if (head.compare(at, 2, "\n\n") == 0 || head.compare(at, 3, "\n\r\n") == 0)
    {
      head.resize(at + (head[at + 1] == '\n' ? 2 : 3));
      break;
    }
  }
  return !head.empty() && head.back() == '\n';
}

// vtkNrrdReader's type names and their sizes.
uint64_t NrrdTypeSize(const std::string& type)
{
  static const std::map<std::string, uint64_t> sizes = { { "signed char", 1 }, { "int8", 1 },
    { "int8_t", 1 }, { "uchar", 1 }, { "unsigned char", 1 }, { "uint8", 1 }, { "uint8_t", 1 },
    { "short", 2 }, { "short int", 2 }, { "signed short", 2 }, { "signed short int", 2 },
    { "int16", 2 }, { "int16_t", 2 }, { "ushort", 2 }, { "unsigned short", 2 },
    { "unsigned short int", 2 }, { "uint16", 2 }, { "uint16_t", 2 }, { "int", 4 },
    { "signed int", 4 }, { "int32", 4 }, { "int32_t", 4 }, { "uint", 4 }, { "unsigned int", 4 },
    { "uint32", 4 }, { "uint32_t", 4 }, { "longlong", 8 }, { "long long", 8 },
    { "long long int", 8 }, { "signed long long", 8 }, { "signed long long int", 8 },
    { "int64", 8 }, { "int64_t", 8 }, { "ulonglong", 8 }, { "unsigned long long", 8 },
    { "unsigned long long int", 8 }, { "uint64", 8 }, { "uint64_t", 8 }, { "float", 4 },
    { "double", 8 } };
  const auto it = sizes.find(Trim(type));
  return it == sizes.end() ? 0 : it->second;
}

// The header's "field: description" lines ("datafile" read as "data file", and so on);
// `repeated` names a field given twice (the reader and this parser might differ on which counts).
std::map<std::string, std::string> NrrdFields(const std::string& head, std::string& repeated)
{
  std::map<std::string, std::string> fields;
  std::istringstream lines(head);
  std::string line;
  std::getline(lines, line); // the magic line
  while (std::getline(lines, line))
  {
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    const size_t colon = line.find(": ");
    if (!line.empty() && line[0] != '#' && colon != std::string::npos)
    {
      static const std::map<std::string, std::string> aliases = { { "datafile", "data file" },
        { "byteskip", "byte skip" }, { "lineskip", "line skip" } };
      std::string field = line.substr(0, colon);
      field = aliases.count(field) ? aliases.at(field) : field;
      repeated = repeated.empty() && fields.count(field) ? field : repeated;
      fields[field] = Trim(line.substr(colon + 2));
    }
  }
  return fields;
}
}

bool ReadNrrdHeader(const std::string& path, const std::string& what,
  std::vector<DataPromise>& promises, std::string& error)
{
  std::string head;
  if (!NrrdHeaderText(path, head))
  {
    error = what + ": not a NRRD file (the header has no end)";
    return false;
  }
  // The fields VTK's reader needs and does not check (without them it reads from no file: found
  // by the fuzz harness): a dimension of 1 to 4, that many sizes, a type and an encoding.
  std::string repeated;
  std::map<std::string, std::string> fields = NrrdFields(head, repeated);
  if (!repeated.empty())
  {
    error =
      what + ": not a NRRD file lamina-render reads (its header gives " + repeated + " twice)";
    return false;
  }
  const int dimension = std::atoi(fields["dimension"].c_str());
  DataPromise p;
  if (dimension < 1 || dimension > 4 ||
    !ParseSizes(fields["sizes"], static_cast<size_t>(dimension), p.Shape) ||
    fields["type"].empty() || fields["encoding"].empty())
  {
    error = what + ": not a NRRD file lamina-render reads (it needs a dimension of 1 to 4, " +
      "as many sizes of 1 to 2^31 - 1, a type and an encoding)";
    return false;
  }
  p.Unit = "values";
  p.TypeName = fields["type"];
  p.TypeSize = NrrdTypeSize(p.TypeName);
  const std::string encoding = fields["encoding"];
  if (p.TypeSize == 0)
  {
    error = what + ": not a NRRD file lamina-render reads (type '" + p.TypeName + "')";
    return false;
  }
  // A detached data file must be one file that exists (VTK's reader reads a missing one from no
  // stream); its lists and patterns are not read here. VTK's reader takes the data from the end
  // of a detached raw file, and from after the header of the file itself.
  const std::string dataFile = fields["data file"];
  p.DataFile = path;
  p.Offset = head.size();
  p.Where = " after its " + std::to_string(head.size()) + "-byte header";
  if (!dataFile.empty())
  {
    if (dataFile.find(' ') != std::string::npos || dataFile.rfind("LIST", 0) == 0)
    {
      error = what + ": a NRRD data file list or pattern is not read (one data file only)";
      return false;
    }
    p.DataFile = Resolve(path, dataFile);
    if (!std::ifstream(p.DataFile).good())
    {
      error = what + ": its NRRD data file '" + p.DataFile + "' cannot be read";
      return false;
    }
    p.Offset = 0;
    p.AtEnd = encoding == "raw";
    p.Holder = "its data file '" + p.DataFile + "'";
    p.Where.clear();
  }
  if (encoding == "gzip" || encoding == "gz")
  {
    p.Encoding = DataPromise::Deflate;
  }
  else if (encoding == "ascii" || encoding == "text" || encoding == "txt")
  {
    p.Encoding = DataPromise::Text;
  }
  else if (encoding != "raw")
  {
    return true; // an encoding VTK's reader refuses
  }
  promises.push_back(p);
  return true;
}

//------------------------------------------------------------------------------
namespace
{
// The legacy reader's type names and their sizes in binary files ("bit" and strings: none).
uint64_t LegacyTypeSize(const std::string& type)
{
  static const std::map<std::string, uint64_t> sizes = { { "unsigned_char", 1 }, { "char", 1 },
    { "signed_char", 1 }, { "short", 2 }, { "unsigned_short", 2 }, { "int", 4 },
    { "unsigned_int", 4 }, { "long", 8 }, { "unsigned_long", 8 }, { "vtktypeint64", 8 },
    { "vtktypeuint64", 8 }, { "vtkidtype", 8 }, { "float", 4 }, { "double", 8 } };
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

// A legacy file's words after its first three lines: keywords and numbers between white space.
struct LegacyWords
{
  const std::string& Text;
  size_t At = 0;
  std::string Next()
  {
    while (this->At < this->Text.size() &&
      std::isspace(static_cast<unsigned char>(this->Text[this->At])))
    {
      ++this->At;
    }
    const size_t start = this->At;
    while (this->At < this->Text.size() &&
      !std::isspace(static_cast<unsigned char>(this->Text[this->At])))
    {
      ++this->At;
    }
    return this->Text.substr(start, this->At - start);
  }
};

// What a structured points file's header gives before its data: DIMENSIONS, POINT_DATA or
// CELL_DATA and its count, and the first attribute's type and components when it is SCALARS or
// COLOR_SCALARS.
struct LegacyLayout
{
  std::vector<uint64_t> Dims; // empty when missing or not 3 sizes of 1 to 2^31 - 1
  bool Cells = false;
  uint64_t Count = 0;
  bool Scalars = false; // SCALARS or COLOR_SCALARS first
  std::string Type;
  uint64_t Components = 1;
};

// The scalars' type and components, up to their LOOKUP_TABLE line; false for another attribute.
bool ParseLegacyScalars(LegacyWords& words, LegacyLayout& layout)
{
  const std::string attribute = Lower(words.Next());
  words.Next(); // the name
  if (attribute == "color_scalars")
  {
    layout.Type = "unsigned_char";
    layout.Components = std::strtoull(words.Next().c_str(), nullptr, 10);
    return layout.Components > 0;
  }
  layout.Type = Lower(words.Next());
  std::string next = Lower(words.Next());
  if (!next.empty() && std::isdigit(static_cast<unsigned char>(next[0])))
  {
    layout.Components = std::strtoull(next.c_str(), nullptr, 10);
    next = Lower(words.Next());
  }
  if (attribute != "scalars" || next != "lookup_table" || layout.Components < 1)
  {
    return false;
  }
  words.Next(); // the table's name
  return true;
}

// False when the file is not structured points, or its header holds something else (field
// data) before POINT_DATA or CELL_DATA: the reader reads it as it is.
bool ParseLegacyLayout(LegacyWords& words, LegacyLayout& layout)
{
  for (std::string key = Lower(words.Next());; key = Lower(words.Next()))
  {
    if (key == "dataset")
    {
      if (Lower(words.Next()) != "structured_points")
      {
        return false;
      }
    }
    else if (key == "dimensions")
    {
      std::string sizes = words.Next(); // one after another: the order of + is not sequenced
      sizes += " " + words.Next();
      sizes += " " + words.Next();
      if (!ParseSizes(sizes, 3, layout.Dims))
      {
        layout.Dims.clear();
      }
    }
    else if (key == "spacing" || key == "aspect_ratio" || key == "origin")
    {
      words.Next(), words.Next(), words.Next();
    }
    else if (key == "point_data" || key == "cell_data")
    {
      layout.Cells = key == "cell_data";
      layout.Count = std::strtoull(words.Next().c_str(), nullptr, 10);
      layout.Scalars = ParseLegacyScalars(words, layout);
      return true;
    }
    else
    {
      return false; // field data, or no attribute
    }
  }
}
}

bool ReadLegacyHeader(const std::string& path, const std::string& what,
  std::vector<DataPromise>& promises, std::string& error)
{
  // Three lines (the version, a title, ASCII or BINARY), then keywords and numbers.
  const std::string head = ReadHead(path, 1 << 20);
  std::string lines[3];
  size_t at = 0;
  for (std::string& line : lines)
  {
    const size_t end = head.find('\n', at);
    if (end == std::string::npos)
    {
      return true; // the reader says what is wrong
    }
    line = Trim(head.substr(at, end - at));
    at = end + 1;
  }
  const bool binary = Lower(lines[2]).rfind("binary", 0) == 0;
  LegacyWords words{ head, at };
  LegacyLayout layout;
  if (lines[0].rfind("# vtk DataFile", 0) != 0 || !ParseLegacyLayout(words, layout))
  {
    return true;
  }
  const std::string data = layout.Cells ? "CELL_DATA" : "POINT_DATA";
  if (layout.Dims.empty())
  {
    error = what + ": not a structured points file lamina-render reads (no DIMENSIONS of " +
      "three sizes of 1 to 2^31 - 1 before its " + data + ")";
    return false;
  }
  DataPromise p;
  p.Shape = layout.Dims;
  if (layout.Cells)
  {
    p.Unit = "cells";
    for (uint64_t& d : p.Shape)
    {
      d = std::max<uint64_t>(d - 1, 1);
    }
  }
  if (layout.Count != p.Values())
  {
    error = what + ": corrupt: " + data + " " + Count(layout.Count) + " is not the " +
      Plural(p.Values(), layout.Cells ? "cell" : "point") + " of its DIMENSIONS " +
      std::to_string(layout.Dims[0]) + " " + std::to_string(layout.Dims[1]) + " " +
      std::to_string(layout.Dims[2]);
    return false;
  }
  p.DataFile = path;
  p.Components = layout.Components;
  p.TypeName = layout.Type;
  p.TypeSize = LegacyTypeSize(layout.Type);
  if (!layout.Scalars || p.TypeSize == 0)
  {
    // Another attribute, or bits or strings: a byte a value, against the memory limit only.
    p.Encoding = DataPromise::Counted;
    p.Exact = false;
    p.TypeName = "of any type";
    p.TypeSize = 1;
    promises.push_back(p);
    return true;
  }
  // Binary data follow the rest of the LOOKUP_TABLE line; text, the white space after it.
  const size_t end =
    binary ? head.find('\n', words.At) : head.find_first_not_of(" \t\r\n", words.At);
  p.Offset = end == std::string::npos ? head.size() : end + (binary ? 1 : 0);
  p.Where = " after its " + std::to_string(p.Offset) + "-byte header";
  p.Encoding = binary ? DataPromise::Raw : DataPromise::Text;
  promises.push_back(p);
  return true;
}
}
