# libho2_option_model: the option policy network, its controller and termination
# logits, the forward filter and its backward pass, the online option draw.
ho2_add_library(options OUTPUT ho2_option_model)
