// ReadXMLImageHeader of LaminaVolumeChecks.h: what a .vti file's arrays promise, from the XML
// its reader parsed, and where their data lie (appended raw, compressed blocks, base64).
#include "LaminaVolumeChecks.h"

#include "vtkXMLDataElement.h"
#include "vtkXMLDataParser.h"
#include "vtkXMLImageDataReader.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <map>

namespace lamina
{
using namespace detail;

namespace
{
// VTK XML's type names and their sizes (strings and bits: none).
uint64_t XMLTypeSize(const std::string& type)
{
  static const std::map<std::string, uint64_t> sizes = { { "Int8", 1 }, { "UInt8", 1 },
    { "Int16", 2 }, { "UInt16", 2 }, { "Int32", 4 }, { "UInt32", 4 }, { "Int64", 8 },
    { "UInt64", 8 }, { "Float32", 4 }, { "Float64", 8 } };
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

// How a .vti file lays out its data (the VTKFile element's attributes, the appended data's).
struct XMLLayout
{
  std::string Path;
  int64_t FileSize = 0;
  uint64_t Word = 4; // header_type: UInt32 or UInt64
  bool BigEndian = false;
  bool Compressed = false;
  std::string AppendedEncoding; // raw or base64
  uint64_t AppendedAt = 0;      // the byte after the appended data's '_'
};

// Reads `count` header words (UInt32 or UInt64) from byte `at` of the file, passing each to
// `take`; false when the file ends first.
template <typename Take>
bool ReadWords(const XMLLayout& layout, uint64_t at, uint64_t count, Take take)
{
  std::ifstream file(layout.Path, std::ios::binary);
  file.seekg(static_cast<std::streamoff>(at));
  for (uint64_t n = 0; n < count; ++n)
  {
    unsigned char b[8] = {};
    if (!file.read(reinterpret_cast<char*>(b), static_cast<std::streamsize>(layout.Word)))
    {
      return false;
    }
    uint64_t w = 0;
    for (uint64_t i = 0; i < layout.Word; ++i)
    {
      w = (w << 8) | b[layout.BigEndian ? i : layout.Word - 1 - i];
    }
    take(n, w);
  }
  return true;
}

// VTK's compressed blocks from byte `at`: a header (blocks, the block size, the last block's
// size, each block's compressed size), then the blocks: they must inflate to the promise's
// bytes, and lie in the file.
bool CheckCompressedBlocks(const DataPromise& p, const XMLLayout& layout, uint64_t at,
  const std::string& what, std::string& error)
{
  const std::string promise = p.Subject + " promises " + p.Describe() + " of data";
  const uint64_t file = static_cast<uint64_t>(std::max<int64_t>(layout.FileSize, 0));
  uint64_t head[3] = {}, compressed = 0;
  if (!ReadWords(layout, at, 3, [&](uint64_t n, uint64_t w) { head[n] = w; }) ||
    Add(at, Multiply(Add(head[0], 3), layout.Word)) > file ||
    !ReadWords(layout, at + 3 * layout.Word, head[0],
      [&](uint64_t, uint64_t w) { compressed = Add(compressed, w); }))
  {
    error = what + ": truncated: " + promise + ", but the file ends at byte " + Count(file) +
      ", within its compressed blocks' header at byte " + Count(at);
    return false;
  }
  const uint64_t inflated =
    head[0] == 0 ? 0 : Add(Multiply(head[0] - 1, head[1]), head[2] == 0 ? head[1] : head[2]);
  const uint64_t from = at + (3 + head[0]) * layout.Word;
  if (inflated < p.Bytes() || Add(from, compressed) > file)
  {
    const bool one = head[0] == 1;
    error = what + ": truncated: " + promise + ", but its " + Plural(head[0], "compressed block") +
      (one ? " inflates to " : " inflate to ") + Plural(inflated, "byte") +
      (one ? " and takes " : " and take ") + Plural(compressed, "byte") + " from byte " +
      Count(from) + ", where the file holds " + Plural(file - std::min(file, from), "byte");
    return false;
  }
  return true;
}

// The base64 characters of an inline array: from the end of its start tag to the next '<'.
uint64_t InlineBase64Characters(const std::string& path, vtkTypeInt64 elementAt)
{
  std::ifstream file(path, std::ios::binary);
  file.seekg(static_cast<std::streamoff>(std::max<vtkTypeInt64>(elementAt, 0)));
  std::vector<char> chunk(1 << 16);
  bool inTag = true;
  uint64_t count = 0;
  while (file.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || file.gcount() > 0)
  {
    for (std::streamsize i = 0; i < file.gcount(); ++i)
    {
      const char c = chunk[static_cast<size_t>(i)];
      if (inTag)
      {
        inTag = c != '>';
      }
      else if (c == '<')
      {
        return count;
      }
      else if (std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/' || c == '=')
      {
        ++count;
      }
    }
  }
  return count;
}

// One DataArray of a piece: what it promises and where its data lie; false when its data are
// found wanting as the header is read (compressed blocks, a raw block header).
bool XMLArrayPromise(vtkXMLDataElement* array, const XMLLayout& layout, const int extent[6],
  bool cells, DataPromise& p, const std::string& what, std::string& error)
{
  p.TypeName = array->GetAttribute("type") ? array->GetAttribute("type") : "";
  p.TypeSize = XMLTypeSize(p.TypeName);
  int components = 1;
  array->GetScalarAttribute("NumberOfComponents", components);
  const std::string format = array->GetAttribute("format") ? array->GetAttribute("format") : "";
  p.Components = static_cast<uint64_t>(std::max(components, 1));
  p.Unit = cells ? "cells" : "points";
  for (int axis = 0; axis < 3; ++axis)
  {
    const int span = extent[2 * axis + 1] - extent[2 * axis];
    p.Shape.push_back(static_cast<uint64_t>(cells ? std::max(span, 1) : span + 1));
  }
  p.DataFile = layout.Path;
  p.Encoding = DataPromise::Counted; // ascii, and compressed base64: the reader checks them
  const bool appended = format == "appended";
  unsigned long long offset = 0;
  if (appended && !array->GetScalarAttribute("offset", offset))
  {
    return true;
  }
  const uint64_t at = Add(layout.AppendedAt, offset);
  if (appended && layout.AppendedEncoding == "raw")
  {
    if (layout.Compressed)
    {
      return CheckCompressedBlocks(p, layout, at, what, error);
    }
    // A word with the data's bytes, then the data.
    uint64_t count = 0;
    if (ReadWords(layout, at, 1, [&](uint64_t, uint64_t w) { count = w; }) && count < p.Bytes())
    {
      error = what + ": corrupt: " + p.Subject + " promises " + p.Describe() +
        " of data, but its block header at byte " + Count(at) + " gives " + Plural(count, "byte");
      return false;
    }
    p.Encoding = DataPromise::Raw;
    p.Offset = Add(at, layout.Word);
    p.Where = " from byte " + Count(p.Offset) + ", where its data begin";
  }
  else if (!layout.Compressed && (format == "binary" || appended))
  {
    p.Encoding = DataPromise::Base64;
    p.Prefix = layout.Word;
    const uint64_t file = static_cast<uint64_t>(std::max<int64_t>(layout.FileSize, 0));
    p.Available = appended ? (file > at ? file - at : 0)
                           : InlineBase64Characters(layout.Path, array->GetXMLByteIndex());
    p.Where = appended ? " from byte " + Count(at) + ", where its data begin" : " in its element";
  }
  return true;
}
}

bool ReadXMLImageHeader(vtkXMLImageDataReader* reader, const std::string& path,
  const std::string& what, std::vector<DataPromise>& promises, std::string& error)
{
  vtkXMLDataParser* parser = reader->GetXMLParser();
  vtkXMLDataElement* root = parser ? parser->GetRootElement() : nullptr;
  vtkXMLDataElement* image = root ? root->FindNestedElementWithName("ImageData") : nullptr;
  if (!image)
  {
    return true; // nothing parsed: the reader reports it
  }
  auto attribute = [](vtkXMLDataElement* e, const char* name)
  { return std::string(e && e->GetAttribute(name) ? e->GetAttribute(name) : ""); };
  XMLLayout layout;
  layout.Path = path;
  layout.FileSize = FileBytes(path);
  layout.Word = attribute(root, "header_type") == "UInt64" ? 8 : 4;
  layout.BigEndian = attribute(root, "byte_order") == "BigEndian";
  layout.Compressed = !attribute(root, "compressor").empty();
  layout.AppendedEncoding = attribute(root->FindNestedElementWithName("AppendedData"), "encoding");
  layout.AppendedAt =
    static_cast<uint64_t>(std::max<vtkTypeInt64>(parser->GetAppendedDataPosition(), 0));
  for (int i = 0; i < image->GetNumberOfNestedElements(); ++i)
  {
    vtkXMLDataElement* piece = image->GetNestedElement(i);
    int extent[6];
    if (std::strcmp(piece->GetName(), "Piece") != 0 ||
      piece->GetVectorAttribute("Extent", 6, extent) != 6 || extent[1] < extent[0] ||
      extent[3] < extent[2] || extent[5] < extent[4])
    {
      continue; // no data: ValidateVolume says what is wrong
    }
    // A piece reaching outside the whole extent: VTK 9.1's reader leaks the arrays it read for
    // it (found by the fuzz harness), and no data of the volume lies there.
    int whole[6];
    if (image->GetVectorAttribute("WholeExtent", 6, whole) == 6 &&
      (extent[0] < whole[0] || extent[1] > whole[1] || extent[2] < whole[2] ||
        extent[3] > whole[3] || extent[4] < whole[4] || extent[5] > whole[5]))
    {
      auto text = [](const int* e)
      {
        std::string t;
        for (int a = 0; a < 6; ++a)
        {
          t += (a ? " " : "") + std::to_string(e[a]);
        }
        return t;
      };
      error = what + ": piece " + std::to_string(i) + "'s extent " + text(extent) +
        " is not inside the whole extent " + text(whole);
      return false;
    }
    for (int j = 0; j < piece->GetNumberOfNestedElements(); ++j)
    {
      vtkXMLDataElement* data = piece->GetNestedElement(j);
      const bool cells = std::strcmp(data->GetName(), "CellData") == 0;
      if (!cells && std::strcmp(data->GetName(), "PointData") != 0)
      {
        continue;
      }
      for (int k = 0; k < data->GetNumberOfNestedElements(); ++k)
      {
        vtkXMLDataElement* array = data->GetNestedElement(k);
        if (std::strcmp(array->GetName(), "DataArray") != 0)
        {
          continue;
        }
        DataPromise p;
        p.Subject = "the array '" + attribute(array, "Name") + "' of piece " + std::to_string(i);
        if (!XMLArrayPromise(array, layout, extent, cells, p, what, error))
        {
          return false;
        }
        if (p.TypeSize > 0)
        {
          promises.push_back(p);
        }
      }
    }
  }
  return true;
}
}
