# libho2_conformance: the conformance suites of the four plugin kinds (`ho2 conformance`).
# The optimizer suite builds option batches, hence the option machinery.
ho2_add_library(conformance OUTPUT ho2_conformance LINKS ho2_options)
