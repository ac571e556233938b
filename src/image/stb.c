/* stb: the one place the stb single-header libraries (Debian's libstb-dev)
 * are compiled. Only rgbe.c calls them. Debian also ships them built as
 * libstb.so, but that build has every decoder; compiled here it is the
 * Radiance decoder only, and the sanitizers see it. */

/* Only the Radiance (.hdr) decoder: nothing else can be handed a file by
 * mistake. No stdio: rgbe.c hands the bytes over itself (it parses the
 * header first). Messages are the user-facing ones ("bad RLE data in
 * HDR"), not the terse internal ones. */
#define STBI_ONLY_HDR
#define STBI_NO_STDIO
#define STBI_FAILURE_USERMSG
#define STB_IMAGE_IMPLEMENTATION

/* The writer keeps its stdio functions, unused (rgbe.c writes through a
 * callback into an atomic file): in this version STBI_WRITE_NO_STDIO also
 * drops stbi_write_hdr_to_func. */
#define STB_IMAGE_WRITE_IMPLEMENTATION

/* Third-party code, as shipped: it is not written for this project's
 * warning flags (an unused parameter, public functions without a prior
 * prototype), and -Werror must not fail on it. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-prototypes"
#include <stb_image.h>
#include <stb_image_write.h>
#pragma GCC diagnostic pop
