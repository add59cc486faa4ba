// Translation unit anchor for swan::io; real sources replace it.
namespace swan {}
