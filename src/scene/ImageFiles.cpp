#include "seisview/scene/ImageFiles.h"

#include <unistd.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <sys/stat.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace seisview::scene {

void writePng(const render::Image& image, const std::string& path) {
    if (image.width <= 0 || image.height <= 0) {
        throw std::runtime_error(path + ": no image to write");
    }
    vtkNew<vtkImageData> data;
    data->SetDimensions(image.width, image.height, 1);
    data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* out = static_cast<unsigned char*>(data->GetScalarPointer());
    const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
    for (std::size_t p = 0; p < pixels; ++p) {
        for (int c = 0; c < 3; ++c) {  // premultiplied over black: the colour itself
            out[p * 3 + c] = static_cast<unsigned char>(
                std::lround(std::clamp(image.rgba[p * 4 + c], 0.0f, 1.0f) * 255.0f));
        }
    }
    // The temporary name ends in .png: VTK's writer does not care, a user listing the folder might.
    const std::string temporary = path + ".partial-" + std::to_string(::getpid()) + ".png";
    vtkNew<vtkPNGWriter> writer;  // VTK's images are rows from the bottom, as ours
    writer->SetInputData(data);
    writer->SetFileName(temporary.c_str());
    writer->Write();
    struct stat written {};
    if (writer->GetErrorCode() != 0 || ::stat(temporary.c_str(), &written) != 0 ||
        written.st_size == 0) {
        std::remove(temporary.c_str());
        throw std::runtime_error(path + ": cannot write the PNG file");
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        std::remove(temporary.c_str());
        throw std::runtime_error(path + ": cannot rename the PNG file into place");
    }
}

render::Image readPng(const std::string& path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) {
        throw std::runtime_error(path + ": no such file");
    }
    vtkNew<vtkPNGReader> reader;
    if (reader->CanReadFile(path.c_str()) == 0) {
        throw std::runtime_error(path + ": not a PNG file");
    }
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkImageData* data = reader->GetOutput();
    int dims[3];
    data->GetDimensions(dims);
    vtkDataArray* scalars = data->GetPointData()->GetScalars();
    auto* bytes = vtkUnsignedCharArray::SafeDownCast(scalars);
    if (reader->GetErrorCode() != 0 || bytes == nullptr || dims[0] <= 0 || dims[1] <= 0 ||
        dims[2] != 1 || bytes->GetNumberOfTuples() != static_cast<vtkIdType>(dims[0]) * dims[1]) {
        throw std::runtime_error(path + ": cannot read the PNG file (8-bit PNG expected)");
    }
    const int channels = bytes->GetNumberOfComponents();
    render::Image image(dims[0], dims[1]);
    const unsigned char* in = bytes->GetPointer(0);
    const std::size_t pixels = static_cast<std::size_t>(dims[0]) * dims[1];
    for (std::size_t p = 0; p < pixels; ++p) {
        const unsigned char* px = in + p * static_cast<std::size_t>(channels);
        const bool grey = channels < 3;
        const float alpha =
            (channels == 2 || channels == 4) ? static_cast<float>(px[channels - 1]) / 255.0f : 1.0f;
        for (int c = 0; c < 3; ++c) {
            image.rgba[p * 4 + c] = static_cast<float>(px[grey ? 0 : c]) / 255.0f * alpha;
        }
        image.rgba[p * 4 + 3] = 1.0f;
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
