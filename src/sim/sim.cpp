// Translation unit anchor for swan::sim; real sources replace it.
namespace swan {}
