#include "seisview/scene/ImageFiles.h"

#include <png.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace seisview::scene {

void writePng(const render::Image& image, const std::string& path) {
    if (image.width <= 0 || image.height <= 0) {
        throw std::runtime_error(path + ": no image to write");
    }
    vtkNew<vtkImageData> data;
    data->SetDimensions(image.width, image.height, 1);
    data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* rgb = static_cast<unsigned char*>(data->GetScalarPointer());
    const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
    for (std::size_t p = 0; p < pixels; ++p) {
        for (int c = 0; c < 3; ++c) {  // premultiplied over black: the colour itself
            rgb[p * 3 + c] = static_cast<unsigned char>(
                std::lround(std::clamp(image.rgba[p * 4 + c], 0.0f, 1.0f) * 255.0f));
        }
    }
    vtkNew<vtkPNGWriter> writer;  // VTK's images are rows from the bottom, as ours
    writer->SetInputData(data);
    writer->WriteToMemoryOn();  // the file is ours to write: clear errors, nothing printed
    writer->Write();
    vtkUnsignedCharArray* bytes = writer->GetResult();
    if (writer->GetErrorCode() != 0 || bytes == nullptr || bytes->GetNumberOfTuples() == 0) {
        throw std::runtime_error(path + ": cannot encode the PNG image");
    }
    // The temporary name ends in .png: a user listing the folder sees what it is.
    const std::string temporary = path + ".partial-" + std::to_string(::getpid()) + ".png";
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) {
            throw std::runtime_error(path + ": cannot create the PNG file (" +
                                     std::strerror(errno) + ")");
        }
        out.write(reinterpret_cast<const char*>(bytes->GetPointer(0)),
                  static_cast<std::streamsize>(bytes->GetNumberOfTuples()));
        out.flush();
        if (!out) {
            out.close();
            std::remove(temporary.c_str());
            throw std::runtime_error(path + ": cannot write the PNG file");
        }
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        const std::string reason = std::strerror(errno);
        std::remove(temporary.c_str());
        throw std::runtime_error(path + ": cannot rename the PNG file into place (" + reason + ")");
    }
}

render::Image readPng(const std::string& path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) {
        throw std::runtime_error(path + ": no such file");
    }
    // libpng's simplified API, not vtkPNGReader: VTK 9.1's reader crashes on a PNG cut short.
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
        const std::string why = png.message;
        png_image_free(&png);
        throw std::runtime_error(path + ": not a readable PNG file (" + why + ")");
    }
    png.format = PNG_FORMAT_RGBA;
    const int width = static_cast<int>(png.width);
    const int height = static_cast<int>(png.height);
    if (width <= 0 || height <= 0 || width > 65536 || height > 65536) {
        png_image_free(&png);
        throw std::runtime_error(path + ": a PNG of " + std::to_string(png.width) + "x" +
                                 std::to_string(png.height) + " pixels is not an image to compare");
    }
    std::vector<unsigned char> rgba(PNG_IMAGE_SIZE(png));
    // A negative row stride: libpng writes the top row last, so rows come from the bottom.
    const auto stride = -static_cast<png_int_32>(PNG_IMAGE_ROW_STRIDE(png));
    if (png_image_finish_read(&png, nullptr, rgba.data(), stride, nullptr) == 0) {
        const std::string why = png.message;
        png_image_free(&png);
        throw std::runtime_error(path + ": cannot read the PNG file (" + why + ")");
    }
    render::Image image(width, height);
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
        const float alpha = static_cast<float>(rgba[i + 3]) / 255.0f;  // over black
        for (int c = 0; c < 3; ++c) {
            image.rgba[i + c] = static_cast<float>(rgba[i + c]) / 255.0f * alpha;
        }
        image.rgba[i + 3] = 1.0f;
    }
    return image;
}

render::Image differenceImage(const render::Image& a, const render::Image& b, float gain) {
    if (a.width != b.width || a.height != b.height) {
        throw std::invalid_argument("images of different sizes");
    }
    render::Image d(a.width, a.height);
    for (std::size_t i = 0; i < d.rgba.size(); i += 4) {
        for (int c = 0; c < 3; ++c) {
            d.rgba[i + c] = std::min(1.0f, gain * std::fabs(a.rgba[i + c] - b.rgba[i + c]));
        }
        d.rgba[i + 3] = 1.0f;
    }
    return d;
}

}  // namespace seisview::scene
