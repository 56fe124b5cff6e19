// Decimal output of exact and CLN numbers.
#pragma once

#include <ginac/ginac.h>

#include <functional>
#include <string>
#include <utility>

namespace punchline {

// Scientific notation with `digits` significant digits, correctly rounded: "-1.2345e-03".
// `v` must be real.
std::string format_number(const GiNaC::numeric& v, int digits);

// f()'s value as format_number, or "inf" / "-inf" where it is infinite (GiNaC's pole_error, or
// InfiniteValue with its sign): an exact field at a square edge.
std::string format_value(const std::function<GiNaC::numeric()>& f, int digits);
// The same with the value as a double (+-inf where infinite), for a table that keeps both.
std::pair<double, std::string> value_and_text(const std::function<GiNaC::numeric()>& f, int digits);

// A finite double's shortest decimal that reads back as it ("12.4"), and that decimal's exact value
// (62/5): how a double a user gave (a TOML number, a Python float) is read, as if typed.
std::string shortest_text(double v);
GiNaC::numeric shortest_decimal(double v);

// A double from a compiled back end: as format_number, or "inf", "-inf", "nan".
std::string format_double(double v, int digits);
// The same into buf (at least 64 chars, digits <= 40), without allocating: the end of the text.
char* format_double_to(char* buf, double v, int digits);

// An exact value as a user reads it: a terminating decimal exactly ("-19.9", up to 17 decimals),
// else format_number's `digits` digits (a range's points, a table's coordinates).
std::string exact_text(const GiNaC::numeric& v, int digits = 17);

// A short, readable form for messages: integers exactly, others with 6 significant digits (the
// real part of a complex value).
std::string short_number(const GiNaC::numeric& v);
// The same of a double read as its shortest decimal ("inf", "nan" as they are).
std::string short_number(double v);

}  // namespace punchline
