// The implementations of the header-only libraries the loaders use, compiled here (with the
// fuzzer's instrumentation) instead of linking Debian's prebuilt libstb and libtinyobjloader.
// JPEG is libjpeg-turbo's (src/io/jpeg_decoder.cpp); stb's decoder is left out, unreachable.
#define STBI_NO_JPEG
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
