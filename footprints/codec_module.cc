// The one place that calls OpenCV's imgcodecs (footprints/codec.h says why
// it is a module of its own). Its entry points have C names, for dlsym; they
// take the C++ objects of the OpenCV both sides link, and never throw.
#include <cstddef>
#include <exception>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

// The module is built with hidden visibility (it exports OpenCV's template
// instances otherwise); these three are its interface.
#define MCSWIFT_EXPORT __attribute__((visibility("default")))

extern "C" {

// Bumped whenever an entry point's signature changes: a stale module from an
// older build is refused rather than called with the wrong arguments.
MCSWIFT_EXPORT int mcswift_imgcodec_abi() { return 1; }

MCSWIFT_EXPORT bool mcswift_imgcodec_decode(const unsigned char* data, std::size_t size, int flags, cv::Mat* out,
                             std::string* error) {
  try {
    const cv::Mat buffer(1, static_cast<int>(size), CV_8UC1, const_cast<unsigned char*>(data));
    *out = cv::imdecode(buffer, flags);
    return true;
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
}

MCSWIFT_EXPORT bool mcswift_imgcodec_encode(const char* extension, const cv::Mat* image, const int* params, std::size_t n_params,
                             std::vector<unsigned char>* out, std::string* error) {
  try {
    const std::vector<int> p(params, params + n_params);
    if (cv::imencode(extension, *image, *out, p)) return true;
    *error = std::string("OpenCV could not encode the image as ") + extension;
  } catch (const std::exception& e) {
    *error = e.what();
  }
  return false;
}

}  // extern "C"
