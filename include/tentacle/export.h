/* tentacle: symbol visibility. Everything is hidden unless marked. */
#ifndef TENTACLE_EXPORT_H
#define TENTACLE_EXPORT_H

#if defined(_WIN32)
#define TN_API __declspec(dllexport)
#define TN_PLUGIN_EXPORT __declspec(dllexport)
#else
#define TN_API __attribute__((visibility("default")))
#define TN_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

#endif
