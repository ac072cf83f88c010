#include "footprints/codec.h"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstddef>
#include <filesystem>
#include <system_error>

#include <opencv2/imgcodecs.hpp>  // its flags only: nothing of imgcodecs is linked here

#include "footprints/footprint.h"

#ifndef MCSWIFT_IMGCODEC_MODULE
#error "MCSWIFT_IMGCODEC_MODULE: the path of the built libmcswift_imgcodec.so (footprints/CMakeLists.txt)"
#endif

namespace mcswift::footprints {

namespace {

constexpr int kAbi = 1;  // codec_module.cc's mcswift_imgcodec_abi()
constexpr const char* kModuleName = "libmcswift_imgcodec.so";

using AbiFn = int (*)();
using DecodeFn = bool (*)(const unsigned char*, std::size_t, int, cv::Mat*, std::string*);
using EncodeFn = bool (*)(const char*, const cv::Mat*, const int*, std::size_t, std::vector<unsigned char>*,
                          std::string*);

struct Module {
  std::string path;
  DecodeFn decode = nullptr;
  EncodeFn encode = nullptr;
  std::string failure;  // why it could not be loaded, or ""
};

std::vector<std::string> Candidates() {
  std::vector<std::string> out;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back((exe.parent_path() / kModuleName).string());
  out.emplace_back(MCSWIFT_IMGCODEC_MODULE);
  return out;
}

Module Load() {
  Module m;
  std::string tried;
  const auto refused = [&tried](const std::string& path, const std::string& why) {
    tried += (tried.empty() ? "'" : ", '") + path + "' (" + why + ")";
  };
  for (const std::string& path : Candidates()) {
    if (::access(path.c_str(), F_OK) != 0) {
      refused(path, "absent");
      continue;
    }
    void* handle = ::dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = ::dlerror();
      refused(path, why ? why : "dlopen failed");
      continue;
    }
    const auto abi = reinterpret_cast<AbiFn>(::dlsym(handle, "mcswift_imgcodec_abi"));
    m.decode = reinterpret_cast<DecodeFn>(::dlsym(handle, "mcswift_imgcodec_decode"));
    m.encode = reinterpret_cast<EncodeFn>(::dlsym(handle, "mcswift_imgcodec_encode"));
    if (abi == nullptr || abi() != kAbi || m.decode == nullptr || m.encode == nullptr) {
      refused(path, "from another build of mcswift");
      ::dlclose(handle);
      m.decode = nullptr;
      m.encode = nullptr;
      continue;
    }
    m.path = path;  // kept open for the life of the process
    return m;
  }
  m.failure = "cannot load mcswift's image codec module " + std::string(kModuleName) + ", looked for at " + tried;
  return m;
}

const Module& Loaded() {
  static const Module module = Load();  // thread-safe, once
  if (!module.failure.empty()) throw FootprintError(module.failure);
  return module;
}

std::vector<unsigned char> Encode(const char* extension, const cv::Mat& image, const std::vector<int>& params) {
  std::vector<unsigned char> out;
  std::string error;
  if (!Loaded().encode(extension, &image, params.data(), params.size(), &out, &error)) throw FootprintError(error);
  return out;
}

}  // namespace

const std::string& CodecModulePath() { return Loaded().path; }

cv::Mat DecodeWithOpenCv(const std::vector<unsigned char>& bytes, bool grey) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX))
    throw FootprintError("an image file of 2 GiB or more (OpenCV decodes less)");
  cv::Mat out;
  std::string error;
  const int flags = cv::IMREAD_ANYDEPTH | (grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_ANYCOLOR);
  if (!Loaded().decode(bytes.data(), bytes.size(), flags, &out, &error))
    throw FootprintError("cannot decode the image: " + error);
  return out;
}

std::vector<unsigned char> EncodePngBytes(const cv::Mat& image) { return Encode(".png", image, {}); }

std::vector<unsigned char> EncodeJpegBytes(const cv::Mat& image, int quality) {
  return Encode(".jpg", image, {cv::IMWRITE_JPEG_QUALITY, quality});
}

}  // namespace mcswift::footprints
