// Native stand-in for avr-libc's <avr/pgmspace.h>: on the host there is one address space, so
// PROGMEM data is ordinary const data and the pgm_read_* accessors are plain loads.
#ifndef ARDUINO_SIM_AVR_PGMSPACE_H
#define ARDUINO_SIM_AVR_PGMSPACE_H

#include <stdint.h>
#include <string.h>

#define PROGMEM
#define PGM_P const char*
#define PGM_VOID_P const void*
#define PSTR(s) (s)

typedef char prog_char;
typedef uint8_t prog_uchar;
typedef uint8_t prog_uint8_t;
typedef uint16_t prog_uint16_t;
typedef uint32_t prog_uint32_t;

inline uint8_t pgm_read_byte_sim(const void* p) { return *static_cast<const uint8_t*>(p); }
inline uint16_t pgm_read_word_sim(const void* p) {
  uint16_t v;
  memcpy(&v, p, sizeof v);
  return v;
}
inline uint32_t pgm_read_dword_sim(const void* p) {
  uint32_t v;
  memcpy(&v, p, sizeof v);
  return v;
}
inline float pgm_read_float_sim(const void* p) {
  float v;
  memcpy(&v, p, sizeof v);
  return v;
}
inline const void* pgm_read_ptr_sim(const void* p) {
  const void* v;
  memcpy(&v, p, sizeof v);
  return v;
}

#define pgm_read_byte(addr) pgm_read_byte_sim((const void*)(addr))
#define pgm_read_byte_near(addr) pgm_read_byte(addr)
#define pgm_read_byte_far(addr) pgm_read_byte(addr)
#define pgm_read_word(addr) pgm_read_word_sim((const void*)(addr))
#define pgm_read_word_near(addr) pgm_read_word(addr)
#define pgm_read_dword(addr) pgm_read_dword_sim((const void*)(addr))
#define pgm_read_float(addr) pgm_read_float_sim((const void*)(addr))
#define pgm_read_ptr(addr) pgm_read_ptr_sim((const void*)(addr))

#define memcpy_P memcpy
#define memcmp_P memcmp
#define strlen_P strlen
#define strcpy_P strcpy
#define strncpy_P strncpy
#define strcmp_P strcmp
#define strncmp_P strncmp
#define strcat_P strcat
#define strstr_P strstr
#define sprintf_P sprintf
#define snprintf_P snprintf
#define printf_P printf

#endif  // ARDUINO_SIM_AVR_PGMSPACE_H
