#include "seisview/segy/HeaderFields.h"

#include <cstring>

namespace seisview::segy {

int fieldWidth(FieldType type) {
    switch (type) {
        case FieldType::Int8:
        case FieldType::UInt8:
            return 1;
        case FieldType::Int16:
        case FieldType::UInt16:
            return 2;
        case FieldType::Int32:
        case FieldType::UInt32:
            return 4;
        default:
            return 8;
    }
}

bool FieldValue::isSigned() const {
    return type == FieldType::Int8 || type == FieldType::Int16 || type == FieldType::Int32 ||
           type == FieldType::Int64;
}

double FieldValue::asDouble() const {
    if (isFloat()) {
        return d;
    }
    return isSigned() ? static_cast<double>(i) : static_cast<double>(u);
}

FieldValue readField(const std::uint8_t* p, FieldType type, Endian e) {
    FieldValue v{type};
    switch (type) {
        case FieldType::Int8:
            v.i = static_cast<std::int8_t>(*p);
            break;
        case FieldType::UInt8:
            v.u = *p;
            break;
        case FieldType::Int16:
            v.i = static_cast<std::int16_t>(loadU16(p, e));
            break;
        case FieldType::UInt16:
            v.u = loadU16(p, e);
            break;
        case FieldType::Int32:
            v.i = static_cast<std::int32_t>(loadU32(p, e));
            break;
        case FieldType::UInt32:
            v.u = loadU32(p, e);
            break;
        case FieldType::Int64:
            v.i = static_cast<std::int64_t>(loadU64(p, e));
            break;
        case FieldType::UInt64:
            v.u = loadU64(p, e);
            break;
        case FieldType::Float64:
            v.d = loadF64(p, e);
            break;
    }
    return v;
}

std::int64_t readInteger(const std::uint8_t* p, int width, Endian e) {
    switch (width) {
        case 1:
            return static_cast<std::int8_t>(*p);
        case 2:
            return static_cast<std::int16_t>(loadU16(p, e));
        case 8:
            return static_cast<std::int64_t>(loadU64(p, e));
        default:
            return static_cast<std::int32_t>(loadU32(p, e));
    }
}

const std::vector<HeaderField>& binaryHeaderFields() {
    using T = FieldType;
    static const std::vector<HeaderField> fields = {
        {"job_id", 3201, T::Int32, "job identification number"},
        {"line_number", 3205, T::Int32, "line number"},
        {"reel_number", 3209, T::Int32, "reel number"},
        {"traces_per_ensemble", 3213, T::Int16, "data traces per ensemble"},
        {"aux_traces_per_ensemble", 3215, T::Int16, "auxiliary traces per ensemble"},
        {"sample_interval", 3217, T::Int16, "sample interval (microseconds or mm)"},
        {"original_sample_interval", 3219, T::Int16, "sample interval of original recording"},
        {"samples_per_trace", 3221, T::UInt16, "samples per data trace"},
        {"original_samples_per_trace", 3223, T::UInt16, "samples per trace of original recording"},
        {"format", 3225, T::Int16, "data sample format code"},
        {"ensemble_fold", 3227, T::Int16, "ensemble fold"},
        {"trace_sorting", 3229, T::Int16, "trace sorting code"},
        {"vertical_sum", 3231, T::Int16, "vertical sum code"},
        {"sweep_frequency_start", 3233, T::Int16, "sweep frequency at start (Hz)"},
        {"sweep_frequency_end", 3235, T::Int16, "sweep frequency at end (Hz)"},
        {"sweep_length", 3237, T::Int16, "sweep length (ms)"},
        {"sweep_type", 3239, T::Int16, "sweep type code"},
        {"sweep_channel", 3241, T::Int16, "trace number of sweep channel"},
        {"sweep_taper_start", 3243, T::Int16, "sweep taper length at start (ms)"},
        {"sweep_taper_end", 3245, T::Int16, "sweep taper length at end (ms)"},
        {"taper_type", 3247, T::Int16, "taper type"},
        {"correlated", 3249, T::Int16, "correlated data traces"},
        {"binary_gain_recovered", 3251, T::Int16, "binary gain recovered"},
        {"amplitude_recovery", 3253, T::Int16, "amplitude recovery method"},
        {"measurement_system", 3255, T::Int16, "measurement system (1 metres, 2 feet)"},
        {"impulse_polarity", 3257, T::Int16, "impulse signal polarity"},
        {"vibratory_polarity", 3259, T::Int16, "vibratory polarity code"},
        {"ext_traces_per_ensemble", 3261, T::Int32, "extended data traces per ensemble"},
        {"ext_aux_traces_per_ensemble", 3265, T::Int32, "extended auxiliary traces per ensemble"},
        {"ext_samples_per_trace", 3269, T::Int32, "extended samples per data trace"},
        {"ext_sample_interval", 3273, T::Float64, "extended sample interval (IEEE double)"},
        {"ext_original_sample_interval", 3281, T::Float64, "extended original sample interval"},
        {"ext_original_samples_per_trace", 3289, T::Int32, "extended original samples per trace"},
        {"ext_ensemble_fold", 3293, T::Int32, "extended ensemble fold"},
        {"byte_order_marker", 3297, T::UInt32, "integer constant 16909060 (0x01020304)"},
        {"revision_major", 3501, T::UInt8, "major SEG-Y format revision number"},
        {"revision_minor", 3502, T::UInt8, "minor SEG-Y format revision number"},
        {"fixed_length_traces", 3503, T::Int16, "fixed length trace flag"},
        {"ext_text_headers", 3505, T::Int16, "number of extended textual headers (-1 variable)"},
        {"max_extra_trace_headers", 3507, T::Int32, "maximum additional 240-byte trace headers"},
        {"time_basis", 3511, T::Int16, "time basis code"},
        {"trace_count", 3513, T::UInt64, "number of traces in this file"},
        {"first_trace_offset", 3521, T::UInt64, "byte offset of the first trace"},
        {"trailer_stanzas", 3529, T::Int32, "number of trailer stanza records"},
    };
    return fields;
}

const std::vector<HeaderField>& traceHeaderFields() {
    using T = FieldType;
    static const std::vector<HeaderField> fields = {
        {"trace_sequence_line", 1, T::Int32, "trace sequence number within line"},
        {"trace_sequence_file", 5, T::Int32, "trace sequence number within file"},
        {"field_record", 9, T::Int32, "original field record number"},
        {"trace_number", 13, T::Int32, "trace number within the field record"},
        {"energy_source_point", 17, T::Int32, "energy source point number"},
        {"cdp", 21, T::Int32, "ensemble (CDP) number"},
        {"cdp_trace", 25, T::Int32, "trace number within the ensemble"},
        {"trace_id", 29, T::Int16, "trace identification code"},
        {"vertical_sum", 31, T::Int16, "vertically summed traces"},
        {"horizontal_stack", 33, T::Int16, "horizontally stacked traces"},
        {"data_use", 35, T::Int16, "data use (1 production, 2 test)"},
        {"offset", 37, T::Int32, "source to receiver distance"},
        {"receiver_elevation", 41, T::Int32, "receiver group elevation"},
        {"source_elevation", 45, T::Int32, "surface elevation at source"},
        {"source_depth", 49, T::Int32, "source depth below surface"},
        {"receiver_datum_elevation", 53, T::Int32, "datum elevation at receiver group"},
        {"source_datum_elevation", 57, T::Int32, "datum elevation at source"},
        {"source_water_depth", 61, T::Int32, "water depth at source"},
        {"receiver_water_depth", 65, T::Int32, "water depth at receiver group"},
        {"elevation_scalar", 69, T::Int16, "scalar for elevations and depths"},
        {"coordinate_scalar", 71, T::Int16, "scalar for coordinates"},
        {"source_x", 73, T::Int32, "source coordinate X"},
        {"source_y", 77, T::Int32, "source coordinate Y"},
        {"group_x", 81, T::Int32, "receiver group coordinate X"},
        {"group_y", 85, T::Int32, "receiver group coordinate Y"},
        {"coordinate_units", 89, T::Int16, "coordinate units"},
        {"weathering_velocity", 91, T::Int16, "weathering velocity"},
        {"subweathering_velocity", 93, T::Int16, "subweathering velocity"},
        {"source_uphole_time", 95, T::Int16, "uphole time at source (ms)"},
        {"group_uphole_time", 97, T::Int16, "uphole time at group (ms)"},
        {"source_static", 99, T::Int16, "source static correction (ms)"},
        {"group_static", 101, T::Int16, "group static correction (ms)"},
        {"total_static", 103, T::Int16, "total static applied (ms)"},
        {"lag_a", 105, T::Int16, "lag time A (ms)"},
        {"lag_b", 107, T::Int16, "lag time B (ms)"},
        {"delay", 109, T::Int16, "delay recording time (ms)"},
        {"mute_start", 111, T::Int16, "mute time start (ms)"},
        {"mute_end", 113, T::Int16, "mute time end (ms)"},
        {"samples", 115, T::UInt16, "number of samples in this trace"},
        {"sample_interval", 117, T::Int16, "sample interval (microseconds)"},
        {"gain_type", 119, T::Int16, "gain type of field instruments"},
        {"gain_constant", 121, T::Int16, "instrument gain constant (dB)"},
        {"initial_gain", 123, T::Int16, "instrument early or initial gain (dB)"},
        {"correlated", 125, T::Int16, "correlated (1 no, 2 yes)"},
        {"sweep_frequency_start", 127, T::Int16, "sweep frequency at start (Hz)"},
        {"sweep_frequency_end", 129, T::Int16, "sweep frequency at end (Hz)"},
        {"sweep_length", 131, T::Int16, "sweep length (ms)"},
        {"sweep_type", 133, T::Int16, "sweep type"},
        {"sweep_taper_start", 135, T::Int16, "sweep taper length at start (ms)"},
        {"sweep_taper_end", 137, T::Int16, "sweep taper length at end (ms)"},
        {"taper_type", 139, T::Int16, "taper type"},
        {"alias_filter_frequency", 141, T::Int16, "alias filter frequency (Hz)"},
        {"alias_filter_slope", 143, T::Int16, "alias filter slope (dB/octave)"},
        {"notch_filter_frequency", 145, T::Int16, "notch filter frequency (Hz)"},
        {"notch_filter_slope", 147, T::Int16, "notch filter slope (dB/octave)"},
        {"low_cut_frequency", 149, T::Int16, "low-cut frequency (Hz)"},
        {"high_cut_frequency", 151, T::Int16, "high-cut frequency (Hz)"},
        {"low_cut_slope", 153, T::Int16, "low-cut slope (dB/octave)"},
        {"high_cut_slope", 155, T::Int16, "high-cut slope (dB/octave)"},
        {"year", 157, T::Int16, "year data recorded"},
        {"day_of_year", 159, T::Int16, "day of year"},
        {"hour", 161, T::Int16, "hour of day"},
        {"minute", 163, T::Int16, "minute of hour"},
        {"second", 165, T::Int16, "second of minute"},
        {"time_basis", 167, T::Int16, "time basis code"},
        {"trace_weighting", 169, T::Int16, "trace weighting factor"},
        {"geophone_roll_position1", 171, T::Int16, "geophone group number of roll switch 1"},
        {"geophone_first_trace", 173, T::Int16, "geophone group number of trace 1"},
        {"geophone_last_trace", 175, T::Int16, "geophone group number of last trace"},
        {"gap_size", 177, T::Int16, "gap size"},
        {"over_travel", 179, T::Int16, "over travel associated with taper"},
        {"cdp_x", 181, T::Int32, "X coordinate of ensemble (CDP) position"},
        {"cdp_y", 185, T::Int32, "Y coordinate of ensemble (CDP) position"},
        {"iline", 189, T::Int32, "inline number (3-D poststack)"},
        {"xline", 193, T::Int32, "crossline number (3-D poststack)"},
        {"shot_point", 197, T::Int32, "shotpoint number"},
        {"shot_point_scalar", 201, T::Int16, "scalar for the shotpoint number"},
        {"trace_value_unit", 203, T::Int16, "trace value measurement unit"},
        {"transduction_mantissa", 205, T::Int32, "transduction constant mantissa"},
        {"transduction_exponent", 209, T::Int16, "transduction constant power of ten"},
        {"transduction_unit", 211, T::Int16, "transduction units"},
        {"device_id", 213, T::Int16, "device/trace identifier"},
        {"time_scalar", 215, T::Int16, "scalar for times in bytes 95-114"},
        {"source_type", 217, T::Int16, "source type/orientation"},
        {"source_direction1", 219, T::Int16, "source energy direction, first"},
        {"source_direction2", 221, T::Int16, "source energy direction, second"},
        {"source_direction3", 223, T::Int16, "source energy direction, third"},
        {"source_measurement_mantissa", 225, T::Int32, "source measurement mantissa"},
        {"source_measurement_exponent", 229, T::Int16, "source measurement power of ten"},
        {"source_measurement_unit", 231, T::Int16, "source measurement unit"},
    };
    return fields;
}

std::optional<HeaderField> traceHeaderField(const std::string& name) {
    for (const HeaderField& field : traceHeaderFields()) {
        if (name == field.name) {
            return field;
        }
    }
    return std::nullopt;
}

}  // namespace seisview::segy
