# SPDX-License-Identifier: Apache-2.0
# The experiment report (issue 14, section 2): check CSVs in, figures (SVG), HTML and a summary out.
# Placeholder: the library, command and tests are being written.
