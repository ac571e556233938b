/* image: allocation of RGB frames and their extra layers. The file formats
 * live in exr.c and png.c. */
#include "image.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static size_t pixel_count(const icg_image *img)
{
    return (size_t)img->width * (size_t)img->height;
}

icg_status icg_image_init(icg_image *img, int width, int height, icg_error *err)
{
    memset(img, 0, sizeof *img);
    if (width < 1 || height < 1 || width > ICG_IMAGE_MAX_SIDE || height > ICG_IMAGE_MAX_SIDE)
        return icg_error_set(err, ICG_ERR_INPUT, "image size %dx%d is out of range (1 to %d a side)",
                             width, height, ICG_IMAGE_MAX_SIDE);
    img->width = width;
    img->height = height;
    img->rgb = calloc(pixel_count(img) * 3, sizeof *img->rgb);
    if (!img->rgb) {
        memset(img, 0, sizeof *img);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for a %dx%d image", width, height);
    }
    return ICG_OK;
}

/* Channel names must stay unique in the EXR file: 3-channel layers get
 * "name.X"-style names, which contain a dot, so forbidding dots in layer names
 * keeps them apart from 1-channel layers, which are named after the layer
 * (or "Z" for depth) and so must not take R, G, B or Z. */
static int layer_name_ok(const char *name, int channels)
{
    if (name[0] == '\0' || strchr(name, '.'))
        return 0;
    if (channels == 1) {
        static const char *const reserved[] = {"R", "G", "B", "Z"};
        for (size_t i = 0; i < sizeof reserved / sizeof reserved[0]; i++)
            if (strcmp(name, reserved[i]) == 0)
                return 0;
    }
    return 1;
}

icg_status icg_image_add_layer(icg_image *img, const char *name, int channels,
                               float **data, icg_error *err)
{
    if (data)
        *data = NULL;
    if (!name)
        return icg_error_set(err, ICG_ERR_INPUT, "layer without a name");
    if (!img->rgb)
        return icg_error_set(err, ICG_ERR_INPUT, "layer \"%s\": image is not initialised", name);
    if (channels != 1 && channels != 3)
        return icg_error_set(err, ICG_ERR_INPUT, "layer \"%s\": %d channels (must be 1 or 3)",
                             name, channels);
    if (strlen(name) >= sizeof img->layers[0].name)
        return icg_error_set(err, ICG_ERR_INPUT, "layer \"%s\": name longer than %zu characters",
                             name, sizeof img->layers[0].name - 1);
    if (!layer_name_ok(name, channels))
        return icg_error_set(err, ICG_ERR_INPUT,
                             "layer \"%s\": name must be non-empty, without '.', and a "
                             "1-channel layer must not be called R, G, B or Z", name);
    if (img->layer_count >= ICG_IMAGE_MAX_LAYERS)
        return icg_error_set(err, ICG_ERR_INPUT, "layer \"%s\": image already has %d layers",
                             name, ICG_IMAGE_MAX_LAYERS);
    for (int i = 0; i < img->layer_count; i++)
        if (strcmp(img->layers[i].name, name) == 0)
            return icg_error_set(err, ICG_ERR_INPUT, "layer \"%s\": added twice", name);

    float *buf = calloc(pixel_count(img) * (size_t)channels, sizeof *buf);
    if (!buf)
        return icg_error_set(err, ICG_ERR_NOMEM, "layer \"%s\": out of memory", name);
    icg_image_layer *layer = &img->layers[img->layer_count++];
    strcpy(layer->name, name);
    layer->channels = channels;
    layer->data = buf;
    if (data)
        *data = buf;
    return ICG_OK;
}

void icg_image_free(icg_image *img)
{
    if (!img)
        return;
    free(img->rgb);
    for (int i = 0; i < img->layer_count; i++)
        free(img->layers[i].data);
    memset(img, 0, sizeof *img);
}
