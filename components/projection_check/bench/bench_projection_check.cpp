// SPDX-License-Identifier: Apache-2.0
// Placeholder: being written.
int main() { return 0; }
