// Accessor reading for the glTF loader (gltf_accessors.hpp).
#include "gltf_accessors.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

namespace softgpu::scene::gltf {

namespace {

// An accessor without a buffer view has no bytes behind it to bound its count, so the count
// is bounded here (besides the byte budget): 2^24 elements is far beyond any real zero-filled
// morph target or placeholder.
constexpr std::size_t kMaxUnbackedCount = std::size_t{1} << 24;

int componentSize(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;  // DOUBLE and others are not glTF 2.0 accessor types
  }
}

int matrixRows(int type) {
  switch (type) {
    case TINYGLTF_TYPE_MAT2: return 2;
    case TINYGLTF_TYPE_MAT3: return 3;
    case TINYGLTF_TYPE_MAT4: return 4;
    default: return 0;
  }
}

// How one element sits in memory: matrix columns start on 4-byte boundaries (glTF 2.0
// section 3.6.2.4 "Data Alignment"), so MAT2 and MAT3 of 1- and 2-byte components are padded.
struct ElementLayout {
  int components = 1;
  int componentBytes = 4;
  int rows = 0;           // matrix rows, 0 for scalars and vectors
  int columnStride = 0;   // bytes between matrix columns
  std::size_t bytes = 0;  // size of one element with its padding

  std::size_t offsetOf(int c) const {
    if (rows == 0) return static_cast<std::size_t>(c) * componentBytes;
    return static_cast<std::size_t>(c / rows) * columnStride + static_cast<std::size_t>(c % rows) * componentBytes;
  }
};

ElementLayout layoutOf(const Context& context, const tinygltf::Accessor& a, const std::string& what) {
  ElementLayout l;
  l.components = componentCount(a.type);
  l.componentBytes = componentSize(a.componentType);
  if (l.components == 0) context.fail(what + ": accessor has an unknown type");
  if (l.componentBytes == 0) {
    context.fail(what + ": accessor has the unsupported componentType " + std::to_string(a.componentType));
  }
  l.rows = matrixRows(a.type);
  if (l.rows) {
    l.columnStride = (l.rows * l.componentBytes + 3) / 4 * 4;
    l.bytes = static_cast<std::size_t>(l.columnStride) * l.rows;
  } else {
    l.bytes = static_cast<std::size_t>(l.components) * l.componentBytes;
  }
  return l;
}

float decodeComponent(const unsigned char* p, int componentType, bool normalized) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0f, -1.0f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      std::uint8_t v = *p;
      return normalized ? v / 255.0f : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0f, -1.0f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0f : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? static_cast<float>(v / 4294967295.0) : static_cast<float>(v);
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? static_cast<float>(std::max(v / 2147483647.0, -1.0)) : static_cast<float>(v);
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

// The bytes of buffer view `index` after checking that it lies inside its buffer.
struct ViewBytes {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
  std::size_t stride = 0;  // the view's byteStride, 0 = tightly packed
};

ViewBytes viewBytes(const Context& context, int index, const std::string& what) {
  const tinygltf::Model& m = context.model;
  const std::string name = "bufferView " + std::to_string(index);
  const tinygltf::BufferView& view = context.at(m.bufferViews, index, what);
  const tinygltf::Buffer& buffer = context.at(m.buffers, view.buffer, name);
  const std::size_t size = buffer.data.size();
  if (view.byteOffset > size || view.byteLength > size - view.byteOffset) {
    context.fail(name + " (bytes " + std::to_string(view.byteOffset) + " to " +
                 std::to_string(view.byteOffset + view.byteLength) + ") exceeds buffer " +
                 std::to_string(view.buffer) + ", which has " + std::to_string(size) + " bytes");
  }
  return {buffer.data.data() + view.byteOffset, view.byteLength, view.byteStride};
}

// Reads `count` elements of `layout` starting `offset` bytes into the view, `stride` apart,
// each component through decode(pointer).
template <class T, class Decode>
void readElements(const Context& context, const ViewBytes& view, std::size_t offset, std::size_t stride,
                  std::size_t count, const ElementLayout& layout, const std::string& what, T* out, Decode decode) {
  if (count == 0) return;
  // offset + (count - 1) * stride + layout.bytes <= view.size, without overflow.
  const bool fits = offset <= view.size && layout.bytes <= view.size - offset &&
                    (count - 1) <= (view.size - offset - layout.bytes) / std::max<std::size_t>(stride, 1);
  if (!fits) {
    context.fail(what + ": " + std::to_string(count) + " elements of " + std::to_string(layout.bytes) +
                 " bytes, " + std::to_string(stride) + " apart from byte " + std::to_string(offset) +
                 ", exceed the buffer view's " + std::to_string(view.size) + " bytes");
  }
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* element = view.data + offset + i * stride;
    for (int c = 0; c < layout.components; ++c) out[i * layout.components + c] = decode(element + layout.offsetOf(c));
  }
}

std::uint32_t decodeUnsigned(const unsigned char* p, int bytes) {
  if (bytes == 1) return *p;
  if (bytes == 2) {
    std::uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

std::vector<std::uint32_t> readSparseIndices(Context& context, const tinygltf::Accessor& a, const std::string& what) {
  const auto& s = a.sparse;
  const int type = s.indices.componentType;
  if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    context.fail(what + ": sparse indices have componentType " + std::to_string(type) +
                 ", not an unsigned integer type");
  }
  if (s.indices.byteOffset < 0) context.fail(what + ": sparse indices have a negative byteOffset");
  const ViewBytes view = viewBytes(context, s.indices.bufferView, what + " sparse indices");
  const ElementLayout layout{1, componentSize(type), 0, 0, static_cast<std::size_t>(componentSize(type))};
  const std::size_t count = static_cast<std::size_t>(s.count);
  if (count > view.size) context.fail(what + ": sparse count " + std::to_string(count) + " exceeds its indices' buffer view");
  context.charge(count * 8, what + " sparse indices");
  std::vector<std::uint32_t> indices(count);
  readElements(context, view, static_cast<std::size_t>(s.indices.byteOffset), layout.bytes, count, layout,
               what + " sparse indices", indices.data(),
               [&](const unsigned char* p) { return decodeUnsigned(p, layout.componentBytes); });
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t v = indices[i];
    if (v >= a.count) {
      context.fail(what + ": sparse index " + std::to_string(v) + " is >= the accessor's count " + std::to_string(a.count));
    }
    if (i > 0 && v <= indices[i - 1]) context.fail(what + ": sparse indices are not strictly increasing");
  }
  return indices;
}

}  // namespace

int componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

std::string typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "an unknown type";
  }
}

const tinygltf::Accessor& accessorOfType(const Context& context, int index, std::initializer_list<int> types,
                                         const std::string& what) {
  const tinygltf::Accessor& a = context.at(context.model.accessors, index, what);
  if (std::find(types.begin(), types.end(), a.type) == types.end()) {
    std::string expected;
    for (int t : types) expected += (expected.empty() ? "" : " or ") + typeName(t);
    context.fail(what + ": accessor " + std::to_string(index) + " is " + typeName(a.type) + ", expected " + expected);
  }
  return a;
}

namespace {

// The elements of accessor `index` as T, each component through decode(pointer, layout).
template <class T, class Decode>
std::vector<T> readAccessor(Context& context, int index, const std::string& what, Decode decode) {
  const tinygltf::Accessor& a = context.at(context.model.accessors, index, what);
  const std::string name = what + " (accessor " + std::to_string(index) + ")";
  const ElementLayout layout = layoutOf(context, a, name);
  const std::size_t count = a.count;
  const auto component = [&](const unsigned char* p) { return decode(p, a.componentType, a.normalized); };

  ViewBytes view;
  if (a.bufferView >= 0) {
    view = viewBytes(context, a.bufferView, name);
    // Every element takes at least one byte of the view: bounds count before any multiplication.
    if (count > view.size) context.fail(name + ": count " + std::to_string(count) + " exceeds its buffer view");
  } else if (count > kMaxUnbackedCount) {
    context.fail(name + ": count " + std::to_string(count) + " without a bufferView exceeds " +
                 std::to_string(kMaxUnbackedCount));
  }
  context.charge(count * layout.components * sizeof(T), name);
  std::vector<T> values(count * layout.components, T(0));

  if (a.bufferView >= 0) {
    if (view.stride && view.stride < layout.bytes) {
      context.fail(name + ": byteStride " + std::to_string(view.stride) + " is smaller than an element (" +
                   std::to_string(layout.bytes) + " bytes)");
    }
    const std::size_t stride = view.stride ? view.stride : layout.bytes;
    readElements(context, view, a.byteOffset, stride, count, layout, name, values.data(), component);
  }
  if (a.sparse.isSparse) {
    const std::vector<std::uint32_t> indices = readSparseIndices(context, a, name);
    if (a.sparse.values.byteOffset < 0) context.fail(name + ": sparse values have a negative byteOffset");
    const ViewBytes valueView = viewBytes(context, a.sparse.values.bufferView, name + " sparse values");
    context.charge(indices.size() * layout.components * sizeof(T), name);
    std::vector<T> replacement(indices.size() * layout.components);
    readElements(context, valueView, static_cast<std::size_t>(a.sparse.values.byteOffset), layout.bytes,
                 indices.size(), layout, name + " sparse values", replacement.data(), component);
    for (std::size_t i = 0; i < indices.size(); ++i) {
      std::copy_n(replacement.begin() + i * layout.components, layout.components,
                  values.begin() + static_cast<std::size_t>(indices[i]) * layout.components);
    }
  }
  return values;
}

}  // namespace

std::vector<float> readFloats(Context& context, int index, const std::string& what) {
  return readAccessor<float>(context, index, what, decodeComponent);
}

std::vector<std::uint32_t> readUnsigned(Context& context, int index, const std::string& what) {
  const tinygltf::Accessor& a = context.at(context.model.accessors, index, what);
  const int t = a.componentType;
  if ((t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
       t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) || a.normalized) {
    context.fail(what + ": accessor " + std::to_string(index) +
                 " must have unsigned integer components (UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT), "
                 "not normalized");
  }
  return readAccessor<std::uint32_t>(context, index, what, [](const unsigned char* p, int type, bool) {
    return decodeUnsigned(p, componentSize(type));
  });
}

}  // namespace softgpu::scene::gltf
