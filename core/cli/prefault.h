/* The heap's first pages mapped in one system call at the command's start (issue 17). */
#ifndef TENTACLE_CLI_PREFAULT_H
#define TENTACLE_CLI_PREFAULT_H

/* Makes the C library's malloc set up its heap, and asks the kernel to map all of it at once
 * (madvise MADV_POPULATE_WRITE, Linux 5.14) instead of one page fault per page as the start
 * touches them: on this project's VMs (shadow paging) a page fault costs 12 to 24 us, a page
 * mapped ahead about 1.3 us and its first touch then about 5 us. Nothing happens where the
 * kernel does not know the advice, or malloc does not take its heap from brk (a sanitizer's). */
void tn_cli_prefault_heap(void);

#endif
