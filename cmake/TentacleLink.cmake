# Link options for every target in the tree (issue 17, start-up).
#
# -z noseparate-code: each shared object and executable gets two LOAD segments (code with its
# read-only data, then the writable data) instead of binutils' default four (headers, code,
# read-only data, data), so the loader makes two mmap calls fewer per library of ours and the
# kernel's fault-around maps code and read-only data of one segment together: `tentacle config`
# takes 119 page faults instead of 124 and 147 system calls instead of 151 (docs/benchmarks.md,
# "Start-up"). The price: the ELF headers and read-only data are mapped executable, as they
# were before binutils 2.31.
include(CheckLinkerFlag)
check_linker_flag(C "LINKER:-z,noseparate-code" TN_HAVE_LD_NOSEPARATE_CODE)
if(TN_HAVE_LD_NOSEPARATE_CODE)
  add_link_options("LINKER:-z,noseparate-code")
endif()
