// Names and text as MATLAB and GNU Octave take them: identifiers for struct fields (run.mat,
// mat_file.hpp; the sidecar's mat_field, column_schema.hpp) and UTF-16 char data.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace antsm::sil {

// namelengthmax of MATLAB and Octave.
inline constexpr std::size_t kMatlabNameMax = 63;

// A valid MATLAB identifier for name: every character other than A-Z a-z 0-9 _ becomes '_'
// (each byte of a UTF-8 sequence); a result that is empty, does not start with a letter or is
// a MATLAB/Octave keyword gets the prefix "x"; then it is cut to 63 characters. Deterministic;
// an identifier maps to itself.
std::string matlab_identifier(std::string_view name);

// matlab_identifier() of each name, made unique in order: a name already taken gets "_2",
// "_3", ... (the first free one, the stem cut so the whole fits 63 characters).
std::vector<std::string> matlab_field_names(const std::vector<std::string>& names);

// UTF-8 text as UTF-16 code units, MATLAB's char; an invalid byte becomes U+FFFD.
std::vector<std::uint16_t> utf16_units(std::string_view utf8);

}  // namespace antsm::sil
