// Image encoding and decoding by OpenCV's imgcodecs, loaded on first use.
//
// Debian's libopencv-imgcodecs links GDAL, GDCM, OpenEXR and through them
// about 120 shared libraries; loading them was nearly all of a process's
// start-up when the executable linked it (`mcswift --help` 144 ms, now
// 15 ms: issue 19, docs/performance.md). The codecs therefore live in a module of their own,
// libmcswift_imgcodec.so, opened with dlopen the first time an image is read
// or written, so that a command which touches no image does not pay for it.
// The module is looked for beside the running executable, then where the
// build put it.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mcswift::footprints {

// cv::imdecode(bytes, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR), or with
// `grey` cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE (the decoder's own grey:
// libjpeg's luma, without upsampling the chroma; libpng's 0.299/0.587/0.114
// weights, those of cv::COLOR_BGR2GRAY): an empty
// matrix when OpenCV cannot decode the bytes; FootprintError when OpenCV
// throws or the module cannot be loaded. The structure checks and
// limits are DecodeImage's (footprint.h); this is the decoder alone.
cv::Mat DecodeWithOpenCv(const std::vector<unsigned char>& bytes, bool grey = false);

// The bytes of a PNG file, and of a baseline JPEG file at a quality of
// 1-100. Throw FootprintError when OpenCV cannot encode the image.
std::vector<unsigned char> EncodePngBytes(const cv::Mat& image);
std::vector<unsigned char> EncodeJpegBytes(const cv::Mat& image, int quality);

// The path of the codec module once it is loaded; throws FootprintError,
// naming every place it looked and the loader's reason, when it cannot be.
const std::string& CodecModulePath();

}  // namespace mcswift::footprints
